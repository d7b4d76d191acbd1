// The CLI's commands by name. Each module exports `run(argv): Promise<unknown>` whose result is printed as JSON.
export type Command = (argv: readonly string[]) => Promise<unknown>;

export const commands: Readonly<Record<string, () => Promise<{ run: Command }>>> = {
  geometry: () => import('./geometry.ts'),
  muscle: () => import('./muscle.ts'),
  run: () => import('./run.ts'),
  bench: () => import('./bench.ts'),
  reach: () => import('./reach.ts'),
};
