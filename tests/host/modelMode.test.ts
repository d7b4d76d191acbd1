import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import {
  crossedJoints,
  floats,
  ModelRefusal,
  ModelRun,
  modelInfo,
  muscleModelOf,
  readModelText,
  rootCoordinates,
  sideOfName,
} from '../../src/host/modelMode.ts';
import { allocateFrame, M_EXCITATION, M_POINT_COUNT, MUSCLE_STRIDE } from '../../src/host/protocol.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { loadFixtureModel, withMillardMuscles } from '../helpers/model.ts';

const ARM26 = readFileSync(new URL('../../e2e/fixtures/arm26/arm26.osim', import.meta.url), 'utf8');
const create = ModelSimulation.create;

describe('reading a model the page sent', () => {
  it('reads arm26 and names what its muscles cross and their side', () => {
    const model = readModelText(ARM26, 'arm26.osim');
    const byName = Object.fromEntries(model.muscles.map((m) => [m.name, crossedJoints(model, m)]));
    expect(byName).toEqual({
      TRIlong: ['r_shoulder', 'r_elbow'],
      TRIlat: ['r_elbow'],
      TRImed: ['r_elbow'],
      BIClong: ['r_shoulder', 'r_elbow'],
      BICshort: ['r_shoulder', 'r_elbow'],
      BRA: ['r_elbow'],
    });
    // The wrist's carpal rows follow couplers of flexion and deviation: a wrist muscle crosses their joints (the
    // couplers' joints named by their independent coordinates' joints), not the welds between the carpals.
    const wrist = loadFixtureModel('wrist_mass');
    const fcr = wrist.muscles.find((m) => m.name === 'FCR')!;
    expect(crossedJoints(wrist, fcr)).toEqual(['elbow', 'radioulnar', 'updown', 'auxprfem-auxprrud']);
    const fdsi = wrist.muscles.find((m) => m.name === 'FDSI')!;
    expect(crossedJoints(wrist, fdsi)).toEqual([
      'elbow',
      'radioulnar',
      'updown',
      'auxprfem-auxprrud',
      'MCP2',
      'PIP',
      'DIP',
    ]);
    const info = modelInfo(model, 'arm26.osim', null, []);
    expect(info.muscles.map((m) => m.side)).toEqual(['r', 'r', 'r', 'r', 'r', 'r']);
    expect(info.coordinates.map((c) => c.name)).toEqual(['r_shoulder_elev', 'r_elbow_flex']);
    // arm26's root is a weld: it does not float, nothing to hold.
    expect(floats(model)).toBe(false);
    expect(rootCoordinates(model)).toEqual([]);
    // A 2D model's planar pelvis (one rotation, two translations) floats in its plane.
    const leg = readModelText(
      readFileSync(new URL('../fixtures/opensim/legacy/leg6dof9musc.osim', import.meta.url), 'utf8'),
      'leg6dof9musc.osim',
    );
    expect(floats(leg)).toBe(true);
    expect(rootCoordinates(leg)).toEqual(['pelvis_tilt', 'pelvis_tx', 'pelvis_ty']);
    // A pelvis of three rotations and two translations (its third translation without a coordinate) floats too.
    const gait = loadFixtureModel('gait2354_simbody');
    const noZ = {
      ...gait,
      joints: gait.joints.map((j) =>
        j.name === 'ground_pelvis' && j.type === 'CustomJoint'
          ? {
              ...j,
              spatialTransform: j.spatialTransform.map((a) =>
                a.name === 'translation3'
                  ? { ...a, coordinates: [], function: { type: 'constant' as const, value: 0 } }
                  : a,
              ),
            }
          : j,
      ),
      coordinates: gait.coordinates.filter((c) => c.name !== 'pelvis_tz'),
    };
    expect(floats(noZ)).toBe(true);
    expect(floats({ ...noZ, coordinates: noZ.coordinates.filter((c) => c.name !== 'pelvis_ty') })).toBe(
      false,
    );
  });

  it("marks a coupler's dependent coordinates: subject_walk_scaled's patellae follow the knees", () => {
    const info = modelInfo(loadFixtureModel('subject_walk_scaled'), 'subject_walk_scaled.osim', 'fixed', []);
    expect(info.coordinates.filter((c) => c.dependent).map((c) => c.name)).toEqual([
      'knee_angle_r_beta',
      'knee_angle_l_beta',
    ]);
    expect(
      modelInfo(readModelText(ARM26, 'arm26.osim'), 'arm26.osim', null, []).coordinates.some(
        (c) => c.dependent,
      ),
    ).toBe(false);
  });

  it("gives the layout its muscles' one class, or 'mixed' when they mix, as the status line lists them", () => {
    expect(muscleModelOf(readModelText(ARM26, 'arm26.osim'))).toBe('thelen');
    expect(muscleModelOf(loadFixtureModel('Tug_of_War_Millard'))).toBe('millard');
    // A model file's own classes, no choice for gait2392: Schutte's arm, the block's rigid-tendon muscle.
    const arm = loadFixtureModel('futureTaskSpace');
    expect(muscleModelOf(arm)).toBe('schutte');
    expect(modelInfo(arm, 'futureTaskSpace.osim', null, []).muscleClasses).toEqual([
      { name: 'Schutte1993Muscle_Deprecated', count: 7 },
    ]);
    expect(muscleModelOf(loadFixtureModel('block_hanging_RigidTendonMuscle'))).toBe('rigidTendon');
    // Two of arm26's Thelen muscles made Millard2012EquilibriumMuscles.
    const text = withMillardMuscles(ARM26, ['BIClong', 'BICshort']);
    const mixed = readModelText(text, 'mixed.osim');
    expect(modelInfo(mixed, 'mixed.osim', null, []).muscleClasses).toHaveLength(2);
    expect(muscleModelOf(mixed)).toBe('mixed');
  });

  it('lists its body actuators after its CoordinateActuators, with their class, bodies and unit', () => {
    const text = readFileSync(
      new URL('../fixtures/opensim/forces/body_actuators.osim', import.meta.url),
      'utf8',
    );
    const info = modelInfo(readModelText(text, 'body_actuators.osim'), 'body_actuators.osim', null, []);
    expect(
      info.actuators.map((a) => [a.name, a.onBodies?.className, a.onBodies?.bodies, a.onBodies?.unit]),
    ).toEqual([
      ['push_local', 'PointActuator', ['shank'], 'N'],
      ['push_global', 'PointActuator', ['thigh'], 'N'],
      ['p2p_local', 'PointToPointActuator', ['sled', 'shank'], 'N'],
      ['p2p_global', 'PointToPointActuator', ['thigh', 'sled'], 'N'],
      ['knee_torque', 'TorqueActuator', ['shank', 'thigh'], 'N m'],
      ['hip_torque', 'TorqueActuator', ['thigh', 'ground'], 'N m'],
    ]);
    expect(info.actuators[1]).toMatchObject({
      coordinate: '',
      optimalForce: 20,
      minControl: -0.5,
      maxControl: 0.5,
    });
  });

  it('says which side a name is on', () => {
    expect(sideOfName('r_elbow')).toBe('r');
    expect(sideOfName('soleus_l')).toBe('l');
    expect(sideOfName('BIClong')).toBeNull();
    expect(sideOfName('bar_x')).toBeNull();
  });

  it('refuses a malformed file with the reader own reason, naming the file', () => {
    expect(() => readModelText('<OpenSimDocument><Model>', 'broken.osim')).toThrow(ModelRefusal);
    expect(() => readModelText('<OpenSimDocument><Model>', 'broken.osim')).toThrow(/^broken\.osim: /);
  });

  it('refuses an unsupported element by name', () => {
    const text = ARM26.replace(
      '<ForceSet name="forceset">\n\t\t\t<objects>',
      '<ForceSet name="forceset">\n\t\t\t<objects>\n<ExpressionBasedCoordinateForce name="x"><coordinate>r_elbow_flex</coordinate></ExpressionBasedCoordinateForce>',
    );
    expect(text).not.toBe(ARM26);
    expect(() => readModelText(text, 'x.osim')).toThrow(
      "x.osim: OpenSimDocument/Model[arm26]/ForceSet[forceset]/objects/ExpressionBasedCoordinateForce[x]: ExpressionBasedCoordinateForce 'x' is not supported",
    );
  });
});

describe('a model run', () => {
  it('runs arm26: the biceps flex the elbow, the frame carries its excitations and muscle lines', async () => {
    const run = await ModelRun.build(readModelText(ARM26, 'arm26.osim'), 'arm26.osim', 'fixed', {}, create);
    const frame = allocateFrame(run.layout);
    run.fill(frame);
    const elbow = run.layout.coordinates.indexOf('r_elbow_flex');
    const start = frame.coordinates[elbow]!;
    run.setExcitations({ BIClong: 1, BICshort: 1 });
    run.sim.step(250);
    run.fill(frame);
    expect(frame.coordinates[elbow]! - start).toBeGreaterThan(0.5);
    const bic = run.layout.muscles.indexOf('BIClong');
    expect(frame.muscles[MUSCLE_STRIDE * bic + M_EXCITATION]).toBe(1);
    expect(frame.muscles[MUSCLE_STRIDE * bic + M_POINT_COUNT]).toBeGreaterThanOrEqual(2);
    expect(run.excitationRecord()).toEqual({ BIClong: 1, BICshort: 1 });
    // The wrapping muscles are drawn over their wraps: more points than their path has, each on the line's slots.
    const model = readModelText(ARM26, 'arm26.osim');
    const counts = Object.fromEntries(
      run.layout.muscles.map((m, i) => [m, frame.muscles[MUSCLE_STRIDE * i + M_POINT_COUNT]!]),
    );
    const pathPoints = Object.fromEntries(model.muscles.map((m) => [m.name, m.path.length]));
    // At the flexed elbow the triceps wrap their cylinders and BIClong its ellipsoid; BRA has no wrap.
    for (const m of ['TRIlong', 'TRIlat', 'TRImed', 'BIClong'])
      expect(counts[m]).toBeGreaterThan(pathPoints[m]!);
    expect(counts.BRA).toBe(2);
    for (let i = 0; i < run.layout.muscles.length; i++) {
      expect(counts[run.layout.muscles[i]!]).toBeLessThanOrEqual(run.layout.pointCapacity[i]!);
    }
    const slots = run.layout.pointCapacity.reduce((a, b) => a + b, 0);
    expect(frame.points.length).toBe(3 * slots);
    expect(frame.points.every(Number.isFinite)).toBe(true);
    // Each massive body is drawn as a ball of its mass; the massless base as nothing.
    expect(run.layout.bodies.map((b) => b.shapes.length)).toEqual([0, 1, 1]);
    run.free();
  });

  it("runs a model of passive forces alone (opensim-core's bushing ball: no muscle, no actuator)", async () => {
    const file = 'BushingForceOffsetModel_30000.osim';
    const text = readFileSync(new URL(`../fixtures/opensim/forces/${file}`, import.meta.url), 'utf8');
    const run = await ModelRun.build(readModelText(text, file), file, 'fixed', {}, create);
    expect(run.layout.muscles).toEqual([]);
    const frame = allocateFrame(run.layout);
    run.sim.step(100);
    run.fill(frame);
    // Its bushing and gravity pull the ball down its slider: OpenSim 4.6 has it at -0.7546 m at 0.2 s (forces.json).
    const h = frame.coordinates[run.layout.coordinates.indexOf('ball_h')]!;
    expect(Math.abs(h + 0.7546)).toBeLessThan(0.01);
    run.free();
  });

  it('opens a floating model on the ground with pelvis free (its floor drawn there) and held without', async () => {
    const gait2354 = loadFixtureModel('gait2354_simbody');
    const free = await ModelRun.build(gait2354, 'gait2354.osim', 'free', {}, create);
    expect(free.info.pelvis).toBe('free');
    expect(free.info.warnings).toEqual([]);
    expect(free.layout.config.pelvis).toBe('free');
    // The ground touches the lowest contact box at the start.
    expect(free.layout.groundHeight).toBeCloseTo(free.sim.lowestContactPoint(), 6);
    free.free();
    const fixed = await ModelRun.build(gait2354, 'gait2354.osim', 'fixed', {}, create);
    expect(fixed.layout.groundHeight).toBeNull();
    expect(fixed.sim.ground).toBeNull();
    fixed.free();
  });
});
