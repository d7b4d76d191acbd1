// The gait2392 forward-dynamics fixtures (tests/fixtures/opensim/forward.json and forward_millard.json, written by
// scripts/reference/forward.py and forward_millard.py) and the one comparison both tests make: the mean of the
// last 0.5 s of hip flexion, knee and ankle on both sides, OpenSim's clipped to the coordinate ranges (it has no
// joint limits; the ragdoll has the model's ranges as limits).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import type { Model } from '../../src/model/schema.ts';
import type { Simulation } from '../../src/sim/simulation.ts';

export interface ForwardPattern {
  readonly name: string;
  readonly excitations: Record<string, number>;
  readonly last_half_second_mean: Record<string, number>;
}

export interface ForwardFixture {
  readonly model: string;
  readonly opensim_version: string;
  readonly settings: { readonly duration_s: number };
  readonly patterns: readonly ForwardPattern[];
}

export function readForwardFixture(name: 'forward.json' | 'forward_millard.json'): ForwardFixture {
  const file = fileURLToPath(new URL(`../fixtures/opensim/${name}`, import.meta.url));
  return JSON.parse(readFileSync(file, 'utf8')) as ForwardFixture;
}

/** The compared coordinates, in the order of lastHalfSecondErrors' result. */
export const COMPARED = ['hip_flexion', 'knee_angle', 'ankle_angle'].flatMap((c) => [`${c}_r`, `${c}_l`]);

const DEG = 180 / Math.PI;

export interface ForwardError {
  readonly coordinate: string;
  /** Last-0.5 s means, deg: ours and OpenSim's (clipped to the range). */
  readonly ours: number;
  readonly reference: number;
}

/**
 * Steps `sim` (already created with the pattern's excitations) through the fixture's duration and returns, per
 * compared coordinate, its last-0.5 s mean beside OpenSim's. Frees the simulation.
 */
export function lastHalfSecondErrors(
  sim: Simulation,
  model: Model,
  fixture: ForwardFixture,
  pattern: ForwardPattern,
): ForwardError[] {
  const index = COMPARED.map((c) => sim.coordinateNames.indexOf(c));
  const steps = Math.round(fixture.settings.duration_s / sim.dt);
  const from = Math.round((fixture.settings.duration_s - 0.5) / sim.dt);
  const sums = new Float64Array(COMPARED.length);
  let n = 0;
  const q = new Float64Array(sim.coordinateNames.length);
  for (let s = 1; s <= steps; s++) {
    sim.step(1);
    if (s > from) {
      sim.coordinates(q);
      index.forEach((k, i) => {
        sums[i]! += q[k]!;
      });
      n++;
    }
  }
  sim.free();
  return COMPARED.map((coordinate, i) => {
    const range = model.coordinates.find((x) => x.name === coordinate)!.range;
    const reference = Math.min(range[1], Math.max(range[0], pattern.last_half_second_mean[coordinate]!));
    return { coordinate, ours: (sums[i]! / n) * DEG, reference: reference * DEG };
  });
}
