// The worst error per output over a fixture's states and where it was: how the muscle models are compared with
// OpenSim's records, output by output.
import { expect, it } from 'vitest';

export interface Worst {
  readonly error: number;
  readonly at: string;
}

/** The worst errors by output, and note(output, error, where) keeping the largest; a NaN, once noted, stays. */
export function worstErrors(): {
  worst: Record<string, Worst>;
  note: (key: string, error: number, at: string) => void;
} {
  const worst: Record<string, Worst> = {};
  const note = (key: string, error: number, at: string) => {
    const w = worst[key];
    if (!w || error > w.error || Number.isNaN(error)) worst[key] = { error, at };
  };
  return { worst, note };
}

/** One test per bounded output: it was noted, and its worst error is below the bound (the message says where). */
export function itEachWithin(
  worst: Readonly<Record<string, Worst>>,
  bounds: Readonly<Record<string, number>>,
): void {
  for (const [key, bound] of Object.entries(bounds)) {
    it(`${key} within ${bound}`, () => {
      expect(worst[key], key).toBeDefined();
      expect(worst[key]!.error, `state ${worst[key]!.at}`).toBeLessThan(bound);
    });
  }
}
