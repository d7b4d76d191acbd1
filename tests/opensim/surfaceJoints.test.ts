// EllipsoidJoint and ScapulothoracicJoint (src/model/kinematics/surfaceJoint.ts: a child sliding on an ellipsoid
// as it turns) against OpenSim 4.6 (tests/fixtures/opensim/surface_joints.json, scripts/reference/surface_joints.py):
// opensim-core's thoracoscapular shoulder, its shoulder model with PathSprings and the IK test's subject1_abdbonepin
// (a 3.x document whose winging axis is off the origin and turned), at the default and six random poses: every
// body's frame, and the paths' lengths and moment arms about the surface joints' coordinates (computeMomentArm: per
// unit generalized speed, the mobilizer's angular velocity). The Rapier construction refuses them by name; they
// run in their own coordinates (the forward case is forwardModels.test.ts's shoulder_scapula).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../src/model/kinematics/forward.ts';
import { coordinateVector, kinematicTree } from '../../src/model/kinematics/tree.ts';
import { ConstructionError, describeMultibody } from '../../src/model/multibody/description.ts';
import { geometryReport } from '../../src/model/path/report.ts';
import type { AnyModel, Model } from '../../src/model/schema.ts';
import { createModelPlant } from '../../src/sim/modelPlant.ts';
import { ReducedSimulation } from '../../src/sim/reducedSimulation.ts';
import { loadFixtureModel } from '../helpers/model.ts';

interface Pose {
  label: string;
  coordinates: Record<string, number>;
  bodies: Record<string, { origin: number[]; rotation: number[] }>;
  paths: Record<string, { length: number; moment_arms: Record<string, number> }>;
}
const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/surface_joints.json', import.meta.url)), 'utf8'),
) as { opensim_version: string; models: Record<string, { surface_coordinates: string[]; poses: Pose[] }> };

/** The model's paths as geometryReport reads them: its muscles, or (a model of PathSprings) its path forces. */
function withPaths(model: AnyModel): Model {
  return (model.muscles.length > 0 ? model : { ...model, muscles: model.pathForces ?? [] }) as Model;
}

/** Worst body origin (m), rotation entry, path length (m) and moment arm (m) against the fixture's poses. */
function worst(name: string) {
  const model = loadFixtureModel(name);
  const tree = kinematicTree(model);
  const out = { origin: 0, rotation: 0, length: 0, arm: 0, bodies: 0, arms: 0 };
  for (const pose of fixture.models[name]!.poses) {
    const bodies = solveTree(tree, coordinateVector(tree, pose.coordinates)).bodies;
    for (const [body, ref] of Object.entries(pose.bodies)) {
      const X = bodies[tree.bodyIndex.get(body)!]!;
      const t = [X.translation.x, X.translation.y, X.translation.z];
      for (let k = 0; k < 3; k++) out.origin = Math.max(out.origin, Math.abs(t[k]! - ref.origin[k]!));
      for (let k = 0; k < 9; k++)
        out.rotation = Math.max(out.rotation, Math.abs(X.rotation[k]! - ref.rotation[k]!));
      out.bodies++;
    }
    if (Object.keys(pose.paths).length === 0) continue;
    const report = geometryReport(withPaths(model), [pose.coordinates])[0]!.muscles;
    for (const [path, ref] of Object.entries(pose.paths)) {
      out.length = Math.max(out.length, Math.abs(report[path]!.length - ref.length));
      for (const [c, want] of Object.entries(ref.moment_arms)) {
        out.arm = Math.max(out.arm, Math.abs((report[path]!.moment_arms[c] ?? 0) - want));
        out.arms++;
      }
    }
  }
  return out;
}

describe('ellipsoid surface joints against OpenSim 4.6', () => {
  it('is OpenSim 4.6', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
  });

  // Measured: the bodies within 4.4e-16 m and 4.4e-16 (rotation entries), the paths' lengths within 2.2e-16 m and
  // their moment arms about abduction, elevation, upward rotation and winging within 1.4e-15 m (the poses
  // assembled onto the AC PointConstraint, as a run's are).
  it('places the thoracoscapular shoulder (ScapulothoracicJoint) as OpenSim does, its paths too', () => {
    const got = worst('ThoracoscapularShoulderModel');
    expect(got.bodies).toBe(49);
    expect(got.arms).toBe(224);
    expect(got.origin).toBeLessThan(1e-15);
    expect(got.rotation).toBeLessThan(1e-15);
    expect(got.length).toBeLessThan(5e-16);
    expect(got.arm).toBeLessThan(3e-15);
  });

  // Measured: 1.1e-16 m, 6.7e-16; PathSprings' lengths 1.1e-16 m, moment arms 3.1e-16 m.
  it('places the shoulder with PathSprings (EllipsoidJoint) as OpenSim does, its paths too', () => {
    const got = worst('testGeometryPathWrapping_ShoulderWrappingWithPathSprings');
    expect(got.arms).toBe(168);
    expect(got.origin).toBeLessThan(3e-16);
    expect(got.rotation).toBeLessThan(1e-15);
    expect(got.length).toBeLessThan(3e-16);
    expect(got.arm).toBeLessThan(6e-16);
  });

  // Measured: 4.4e-16 m and 7.8e-16.
  it('places subject1_abdbonepin (a turned winging axis off the origin) as OpenSim does', () => {
    const got = worst('subject1_abdbonepin');
    expect(got.bodies).toBe(49);
    expect(got.origin).toBeLessThan(1e-15);
    expect(got.rotation).toBeLessThan(1.2e-15);
  });

  it("pulls through a wrap's tangent point that sits on the insertion, where OpenSim's direction is NaN", () => {
    // The thoracoscapular shoulder at 1 s of a run (thorax free, muscles at rest): PectoralisMinor's second
    // tangent point on the thorax's wrap ellipsoid lies on its insertion on the scapula; OpenSim 4.6's
    // computeMomentArm there is NaN (checked at this pose), which as forces had stopped the run.
    const pose: Record<string, number> = {
      ground_thorax_rot_x: 0.27156119594094147,
      ground_thorax_rot_y: 0.03401266013279386,
      ground_thorax_rot_z: 0.4524705804223897,
      ground_thorax_tx: -0.004231306990633807,
      ground_thorax_ty: 0.004030359770342678,
      ground_thorax_tz: -0.000783518460750703,
      clav_prot: -0.41617033277792614,
      clav_elev: -0.2861290055783077,
      scapula_abduction: -0.5181937395954835,
      scapula_elevation: -0.19358143389316906,
      scapula_upward_rot: 0.10440900926334495,
      scapula_winging: 0.3940513360904851,
      plane_elv: -0.5487968554262522,
      shoulder_elv: 0.6916350204530947,
      axial_rot: 0.19944527002555984,
      elbow_flexion: 5.1934881151822426e-24,
      pro_sup: 0.5989969992844539,
    };
    const model = loadFixtureModel('ThoracoscapularShoulderModel');
    const only = { ...model, muscles: model.muscles.filter((m) => m.name === 'PectoralisMinor') } as Model;
    const report = geometryReport(only, [pose])[0]!.muscles.PectoralisMinor!;
    expect(report.length).toBeCloseTo(0.1121096075287202, 15);
    for (const arm of Object.values(report.moment_arms)) expect(Number.isFinite(arm)).toBe(true);
  });

  it('is refused by the Rapier construction by name and runs in its own coordinates', async () => {
    const model = loadFixtureModel('ThoracoscapularShoulderModel');
    expect(() => describeMultibody(model)).toThrow(ConstructionError);
    expect(() => describeMultibody(model)).toThrow(
      /joint scapulothoracic: a ScapulothoracicJoint slides its child on an ellipsoid as it turns/,
    );
    const plant = await createModelPlant(model, {
      hold: ['ground_thorax_rot_x', 'ground_thorax_rot_y', 'ground_thorax_rot_z'],
    });
    expect(plant).toBeInstanceOf(ReducedSimulation);
    plant.step(10);
    expect(plant.coordinates().every(Number.isFinite)).toBe(true);
  });
});
