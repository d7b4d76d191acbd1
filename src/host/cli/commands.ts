// The CLI's commands by name. Each module exports `run(argv, warn): Promise<unknown>` whose result is printed as
// JSON (a string as it is); `warn` says on stderr what input was clamped or rounded.
import type { Warn } from './io.ts';

export type Command = (argv: readonly string[], warn: Warn) => Promise<unknown>;

export const commands: Readonly<Record<string, () => Promise<{ run: Command }>>> = {
  geometry: () => import('./geometry.ts'),
  muscle: () => import('./muscle.ts'),
  run: () => import('./run.ts'),
  bench: () => import('./bench.ts'),
  reach: () => import('./reach.ts'),
};
