// Clamped ranges of multi-coordinate joints hold in the model simulation: a rod (a thigh's proportions) swinging
// down on a ball joint (three CustomJoint rotations, all clamped) and on a universal joint (two) stays within
// its ranges to the ragdoll's limit law's overshoot; with limitClamped false (OpenSim 4.6's forward dynamics)
// it swings through.
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../src/model/kinematics/forward.ts';
import { POSE_STRIDE, VELOCITY_STRIDE } from '../../src/model/kinematics/layout.ts';
import { packPoses } from '../../src/model/kinematics/packed.ts';
import { describeMultibody } from '../../src/model/multibody/description.ts';
import type { Model } from '../../src/model/schema.ts';
import { ModelLimits } from '../../src/sim/modelLimits.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { loadFixtureModel } from '../helpers/model.ts';
import { customAxes, syntheticModel } from '../helpers/syntheticModel.ts';

/** A rod hanging from ground on a CustomJoint turning about x, y, z by `coordinates` (null: that axis held at 0). */
function rod(
  coordinates: readonly (string | null)[],
  clamped: Readonly<Record<string, [number, number]>>,
): Model {
  const spatialTransform = customAxes(
    coordinates.map((c) =>
      c ? { coordinate: c, function: { type: 'linear', coefficients: [1, 0] } } : null,
    ),
  );
  const names = coordinates.filter((c): c is string => c !== null);
  return syntheticModel({
    bodies: [{ name: 'rod', mass: 2, massCenter: [0, -0.4, 0], inertia: [0.03, 0.008, 0.03, 0, 0, 0] }],
    joints: [
      {
        name: 'hinge',
        type: 'CustomJoint',
        parent: 'ground',
        child: 'rod',
        parentFrame: { translation: [0, 1, 0], orientation: [0, 0, 0] },
        childFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
        spatialTransform,
      },
    ],
    coordinates: names.map((name) => ({
      name,
      joint: 'hinge',
      motionType: 'rotational' as const,
      // Starting near horizontal about z: gravity swings the rod down towards 0.
      defaultValue: name === 'rz' ? 1.4 : 0.05,
      range: clamped[name] ?? [-3, 3],
      clamped: name in clamped,
      locked: false,
    })),
  });
}

/** Each coordinate's least and greatest value over 1.5 s (2 ms steps), by name. */
async function swing(model: Model, limitClamped = true) {
  const sim = await ModelSimulation.create(model, { limitClamped });
  const n = sim.coordinateNames.length;
  const lo = new Float64Array(n).fill(Number.POSITIVE_INFINITY);
  const hi = new Float64Array(n).fill(Number.NEGATIVE_INFINITY);
  const q = new Float64Array(n);
  for (let s = 0; s < 750; s++) {
    sim.step(1);
    sim.coordinates(q);
    expect(q.every(Number.isFinite)).toBe(true);
    for (let i = 0; i < n; i++) {
      lo[i] = Math.min(lo[i]!, q[i]!);
      hi[i] = Math.max(hi[i]!, q[i]!);
    }
  }
  sim.free();
  return Object.fromEntries(sim.coordinateNames.map((c, i) => [c, [lo[i]!, hi[i]!] as const]));
}

/** How far each coordinate went past its range (rad, 0 inside). */
function excess(model: Model, reached: Record<string, readonly [number, number]>): number {
  return Math.max(
    ...model.coordinates.map((c) =>
      Math.max(0, c.range[0] - reached[c.name]![0], reached[c.name]![1] - c.range[1]),
    ),
  );
}

const DEG = Math.PI / 180;

describe('clamped ranges of multi-coordinate joints', () => {
  it('hold a rod on a ball joint within its ranges, and let it through when limitClamped is false', async () => {
    const model = rod(['rx', 'ry', 'rz'], { rx: [-0.3, 0.3], ry: [-0.3, 0.3], rz: [0.8, 2] });
    const sim = await ModelSimulation.create(model);
    expect(sim.description.joints.map((j) => j.kind)).toEqual(['spherical']);
    sim.free();
    const held = await swing(model);
    // It reaches the bounds (rz swings down onto 0.8, rx and ry are kicked out to theirs)...
    expect(held.rz![0]).toBeLessThan(0.8);
    expect(held.rx![1]).toBeGreaterThan(0.29);
    // ...and passes them by at most 1.31 deg (measured: rx's upper bound; rz 0.62 deg), within the 2 deg ramp.
    expect(excess(model, held)).toBeLessThan(1.4 * DEG);
    const free = await swing(model, false);
    expect(free.rz![0]).toBeLessThan(-1.3);
  });

  it('hold a rod on a universal joint within its ranges', async () => {
    const model = rod(['rx', null, 'rz'], { rx: [-0.3, 0.3], rz: [0.8, 2] });
    const sim = await ModelSimulation.create(model);
    expect(sim.description.joints.map((j) => j.kind)).toEqual(['universal']);
    sim.free();
    const held = await swing(model);
    expect(held.rz![0]).toBeLessThan(0.8);
    // Measured: 0.64 deg past rz's lower bound.
    expect(excess(model, held)).toBeLessThan(0.7 * DEG);
    const free = await swing(model, false);
    expect(free.rz![0]).toBeLessThan(-1.3);
  });

  it('add their torques without heap objects (subject_walk_scaled, both hips past a bound)', () => {
    const model = loadFixtureModel('subject_walk_scaled');
    const d = describeMultibody(model);
    const limits = ModelLimits.of(d, model, 0.001)!;
    const q = Float64Array.from(d.initial);
    const index = (name: string) => model.coordinates.findIndex((c) => c.name === name);
    for (const [name, side] of [
      ['hip_flexion_r', 1],
      ['hip_adduction_l', 0],
      ['hip_rotation_r', 0],
    ] as const) {
      const i = index(name);
      q[i] = model.coordinates[i]!.range[side] + (side === 1 ? 0.05 : -0.05);
    }
    const poses = packPoses(
      solveTree(d.tree, q).bodies.slice(1),
      new Float64Array(POSE_STRIDE * d.bodies.length),
    );
    const velocities = new Float64Array(VELOCITY_STRIDE * d.bodies.length).map((_, i) => 0.3 * Math.sin(i));
    const byRate = new Float64Array(q.length);
    const round = () => {
      byRate.fill(0);
      limits.add(q, poses, velocities, byRate);
    };
    round();
    expect(Array.from(byRate).filter((t) => t !== 0)).toHaveLength(3);
    for (let i = 0; i < 5000; i++) round(); // optimized before measuring
    // Heap growth over a burst of rounds in which no collection ran (one that shrank the heap is taken again).
    let bytes = Number.NaN;
    for (let attempt = 0; attempt < 20 && !(bytes >= 0); attempt++) {
      const h0 = process.memoryUsage().heapUsed;
      for (let i = 0; i < 200; i++) round();
      bytes = (process.memoryUsage().heapUsed - h0) / 200;
    }
    expect(bytes).toBeGreaterThanOrEqual(0);
    // With poseOf, compose, jointRates and inverse3's arrays a call grew the heap by about 25 kB here (3.5 kB
    // under tsx); what is left (0.6 to 1.3 kB) is doubles boxed across calls V8 does not inline (the joints'
    // functions, libm, the ragdoll's implicitTorques).
    expect(bytes).toBeLessThan(2 * 1024);
  });
});
