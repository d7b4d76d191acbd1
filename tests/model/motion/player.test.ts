import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { POSE_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { coordinatesAt, mapMotion, valueAt } from '../../../src/model/motion/mapping.ts';
import { MotionPlayer } from '../../../src/model/motion/player.ts';
import { type Motion, readMotion } from '../../../src/model/motion/read.ts';
import { MuscleSet } from '../../../src/model/muscle/muscleSet.ts';
import { presetRules } from '../../../src/model/preset.ts';
import { buildRagdollSpec } from '../../../src/model/ragdoll/spec.ts';
import { Simulation } from '../../../src/sim/simulation.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const spec = buildRagdollSpec(model);
const WALK = fileURLToPath(new URL('../../../public/motion/subject01_walk1_ik.mot', import.meta.url));
const walk = readMotion(readFileSync(WALK, 'utf8'), { fileName: 'subject01_walk1_ik.mot' });
const n = model.muscles.length;

const muscles = () =>
  new MuscleSet(model, {
    preset: 'seed',
    rules: presetRules('seed'),
    activationDynamics: true,
    substeps: 1,
    fiberInterval: 1,
  });
const player = (motion: Motion) =>
  new MotionPlayer(model, spec, motion, mapMotion(motion, model, spec), muscles());

/** A states file (radians) with one row per pose, at t = 0, 1, 2, ... */
function posesFile(
  poses: readonly Readonly<Record<string, number>>[],
  extra: Record<string, number[]> = {},
): Motion {
  const names = model.coordinates.map((c) => c.name);
  const header = [
    'poses',
    'version=1',
    'inDegrees=no',
    'endheader',
    ['time', ...names, ...Object.keys(extra)].join('\t'),
  ];
  const rows = poses.map((p, i) =>
    [
      i,
      ...names.map((c) => p[c] ?? model.coordinates.find((x) => x.name === c)!.defaultValue),
      ...Object.values(extra).map((v) => v[i]!),
    ].join('\t'),
  );
  return readMotion([...header, ...rows].join('\n'));
}

describe('MotionPlayer', () => {
  it('poses the ragdoll so its coordinates read back as the walk file interpolated, at any time', () => {
    const p = player(walk);
    expect([p.start, p.end]).toEqual([0.5, 4]);
    const want = new Float64Array(p.mapping.coordinates.length);
    let worst = 0;
    for (let t = 0.4; t <= 4.1; t += 0.0371) {
      p.seek(t, new Float64Array(n));
      coordinatesAt(walk, p.mapping, t, want);
      for (let i = 0; i < want.length; i++) worst = Math.max(worst, Math.abs(p.coordinates[i]! - want[i]!));
    }
    // Measured 4.5e-16 rad: forward kinematics and the joints' read-back agree to rounding.
    expect(worst).toBeLessThan(1e-14);
    expect(p.time).toBe(4);
  });

  it('moves the root with the pelvis translations', () => {
    const p = player(walk);
    p.seek(2.3, new Float64Array(n));
    for (const [i, c] of ['pelvis_tx', 'pelvis_ty', 'pelvis_tz'].entries()) {
      expect(p.poses[i]).toBeCloseTo(valueAt(walk, walk.labels.indexOf(c), 2.3), 14);
    }
    // A pelvis_tx of 1 m carries every body 1 m forward (the walk itself is on a treadmill: pelvis_tx
    // stays within 0.58..0.61 m).
    const q = player(posesFile([{}, { pelvis_tx: 1 }]));
    q.seek(0, new Float64Array(n));
    const before = Float64Array.from(q.poses);
    q.seek(1, new Float64Array(n));
    for (let b = 0; b < spec.bodies.length; b++) {
      expect(q.poses[POSE_STRIDE * b]! - before[POSE_STRIDE * b]!).toBeCloseTo(1, 14);
      expect(q.poses[POSE_STRIDE * b + 1]).toBe(before[POSE_STRIDE * b + 1]);
    }
  });

  it("gives OpenSim's MTU lengths at OpenSim's geometry poses (the ones without subtalar or mtp)", () => {
    const fixture = JSON.parse(
      readFileSync(fileURLToPath(new URL('../../fixtures/opensim/geometry.json', import.meta.url)), 'utf8'),
    ) as { poses: { coordinates: Record<string, number>; muscles: Record<string, { length: number }> }[] };
    const feet = ['subtalar_angle_r', 'subtalar_angle_l', 'mtp_angle_r', 'mtp_angle_l'];
    const poses = fixture.poses.filter((p) => feet.every((c) => (p.coordinates[c] ?? 0) === 0));
    expect(poses.length).toBe(55);
    const p = player(posesFile(poses.map((x) => x.coordinates)));
    let worst = 0;
    poses.forEach((pose, i) => {
      p.seek(i, new Float64Array(n));
      model.muscles.forEach((m, k) => {
        worst = Math.max(worst, Math.abs(p.geometry.lengths[k]! - pose.muscles[m.name]!.length));
      });
    });
    // The paths on the posed ragdoll are OpenSim's to rounding (measured 3.3e-16 m).
    expect(worst).toBeLessThan(1e-14);
  });

  it('equilibrates the muscles as the simulation does at the start of a run, at the excitations given', async () => {
    const pose = {
      hip_flexion_r: 0.6,
      knee_angle_r: -1.1,
      ankle_angle_r: 0.2,
      hip_flexion_l: -0.2,
      lumbar_extension: -0.1,
    };
    const excitations = Object.fromEntries(model.muscles.map((m, i) => [m.name, (i % 7) / 7]));
    const sim = await Simulation.create(model, { initialPose: pose, excitations });
    const p = player(posesFile([pose, pose]));
    p.seek(
      0.5,
      Float64Array.from(model.muscles, (m) => excitations[m.name]!),
    );
    const forces = sim.forces();
    const fibers = sim.fiberLengths();
    let worstForce = 0;
    let worstFiber = 0;
    for (let k = 0; k < n; k++) {
      worstForce = Math.max(worstForce, Math.abs(p.muscles.tensions[k]! - forces[k]!));
      worstFiber = Math.max(worstFiber, Math.abs(p.muscles.fiberLengths[k]! - fibers[k]!));
      expect(p.muscles.activations[k]).toBe(sim.activations()[k]);
    }
    sim.free();
    // The simulation's bodies sit in Rapier's single-precision poses, the player's in doubles: measured 7.0e-4 N
    // and 1.8e-8 m apart.
    expect(worstForce).toBeLessThan(2e-3);
    expect(worstFiber).toBeLessThan(5e-8);
  });

  it("takes the file's activations where it has them, the excitations given for the rest", () => {
    const sar = model.muscles.findIndex((m) => m.name === 'sar_r');
    const p = player(posesFile([{}, {}], { '/forceset/sar_r/activation': [0.2, 0.6] }));
    expect(p.fileActivations).toBe(true);
    p.seek(0.5, new Float64Array(n).fill(0.05));
    expect(p.muscles.activations[sar]).toBeCloseTo(0.4, 15);
    expect(p.muscles.activations[sar + 1]).toBe(0.05);
  });

  it('gives the body centre of mass of the posed bodies', () => {
    const p = player(posesFile([{}, { pelvis_tx: 1 }]));
    p.seek(0, new Float64Array(n));
    const a = p.centreOfMass(new Float64Array(3));
    p.seek(1, new Float64Array(n));
    const b = p.centreOfMass(new Float64Array(3));
    expect(b[0]! - a[0]!).toBeCloseTo(1, 12);
    expect(b[1]).toBeCloseTo(a[1]!, 12);
    // Standing at the model's default pose the centre of mass is about 1 m above ground (pelvis_ty 0.95 m).
    expect(a[1]).toBeGreaterThan(0.8);
    expect(a[1]).toBeLessThan(1.2);
  });
});
