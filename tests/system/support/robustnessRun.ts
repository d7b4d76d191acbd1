// The robustness property's pieces, shared by tests/system/robustness.test.ts (the suite's depth) and deeper,
// env-gated runs of the same property: random excitation schedules for all 92 muscles, and one run of a
// schedule that records the worst of every checked quantity, so a deep run can report its margins.
import fc from 'fast-check';
import type { Model } from '../../../src/model/schema.ts';
import { Simulation, type SimulationOptions } from '../../../src/sim/simulation.ts';

export interface Segment {
  readonly steps: number;
  readonly u: readonly number[];
}

/** 1 to 3 segments of 20 to 300 steps, each with its excitations: all 1, all 0, random, or a few on. */
export function scheduleArbitrary(n: number): fc.Arbitrary<Segment[]> {
  const excitationSet = fc.oneof(
    fc.constant(new Array<number>(n).fill(1)),
    fc.constant(new Array<number>(n).fill(0)),
    fc.array(fc.double({ min: 0, max: 1, noNaN: true }), { minLength: n, maxLength: n }),
    // A few muscles strongly on, the rest off: the lopsided cases.
    fc
      .uniqueArray(fc.integer({ min: 0, max: n - 1 }), { minLength: 1, maxLength: 12 })
      .map((on) => Array.from({ length: n }, (_, i) => (on.includes(i) ? 1 : 0))),
  );
  return fc.array(fc.record({ steps: fc.integer({ min: 20, max: 300 }), u: excitationSet }), {
    minLength: 1,
    maxLength: 3,
  });
}

/** The worst of each checked quantity over a run. */
export interface Worst {
  /** Every coordinate, body velocity and muscle force stayed finite. */
  finite: boolean;
  /** m/s, the fastest body frame origin. */
  speed: number;
  speedBody: string;
  /** m, the widest joint separation. */
  separation: number;
  separationJoint: string;
  /** rad past a coordinate's limit (negative: never reached a limit by that much). */
  limitExcess: number;
  limitCoordinate: string;
  /** Step at which each worst occurred. */
  steps: { speed: number; separation: number; limit: number };
}

export function emptyWorst(): Worst {
  return {
    finite: true,
    speed: 0,
    speedBody: '',
    separation: 0,
    separationJoint: '',
    limitExcess: Number.NEGATIVE_INFINITY,
    limitCoordinate: '',
    steps: { speed: -1, separation: -1, limit: -1 },
  };
}

/** Merges b into a (the worse of each). */
export function mergeWorst(a: Worst, b: Worst): Worst {
  a.finite &&= b.finite;
  if (b.speed > a.speed) {
    a.speed = b.speed;
    a.speedBody = b.speedBody;
    a.steps.speed = b.steps.speed;
  }
  if (b.separation > a.separation) {
    a.separation = b.separation;
    a.separationJoint = b.separationJoint;
    a.steps.separation = b.steps.separation;
  }
  if (b.limitExcess > a.limitExcess) {
    a.limitExcess = b.limitExcess;
    a.limitCoordinate = b.limitCoordinate;
    a.steps.limit = b.steps.limit;
  }
  return a;
}

/** Runs one schedule from the initial state, checking every step; returns the worst seen. */
export async function runSchedule(
  model: Model,
  options: SimulationOptions,
  segments: readonly Segment[],
): Promise<Worst> {
  const sim = await Simulation.create(model, options);
  const worst = emptyWorst();
  const limits = sim.spec.joints.flatMap((j) =>
    j.coordinates.map((c, k) => ({ name: c, index: sim.coordinateNames.indexOf(c), range: j.ranges[k]! })),
  );
  const q = new Float64Array(sim.coordinateNames.length);
  const v = new Float64Array(6 * sim.bodyNames.length);
  const separations = new Float64Array(sim.spec.joints.length);
  const forces = new Float32Array(sim.muscleNames.length);
  let step = 0;
  try {
    for (const seg of segments) {
      seg.u.forEach((u, m) => {
        sim.setExcitation(sim.muscleNames[m]!, u);
      });
      for (let s = 0; s < seg.steps; s++, step++) {
        sim.step(1);
        sim.coordinates(q);
        sim.bodyVelocities(v);
        sim.jointSeparations(separations);
        sim.forces(forces);
        for (const x of q) if (!Number.isFinite(x)) worst.finite = false;
        for (const x of v) if (!Number.isFinite(x)) worst.finite = false;
        for (const f of forces) if (!Number.isFinite(f)) worst.finite = false;
        for (let b = 0; b < sim.bodyNames.length; b++) {
          const speed = Math.hypot(v[6 * b]!, v[6 * b + 1]!, v[6 * b + 2]!);
          if (speed > worst.speed) {
            worst.speed = speed;
            worst.speedBody = sim.bodyNames[b]!;
            worst.steps.speed = step;
          }
        }
        separations.forEach((d, j) => {
          if (d > worst.separation) {
            worst.separation = d;
            worst.separationJoint = sim.spec.joints[j]!.name;
            worst.steps.separation = step;
          }
        });
        for (const { name, index, range } of limits) {
          const excess = Math.max(range[0] - q[index]!, q[index]! - range[1]);
          if (excess > worst.limitExcess) {
            worst.limitExcess = excess;
            worst.limitCoordinate = name;
            worst.steps.limit = step;
          }
        }
        if (!worst.finite) return worst;
      }
    }
  } finally {
    sim.free();
  }
  return worst;
}
