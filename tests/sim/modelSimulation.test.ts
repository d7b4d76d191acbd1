// A model simulated body for body in Rapier agrees with its own equations of motion in joint space: a
// pendulum on a CustomJoint hinge with turned joint frames and a function theta = 2 q, against RK4 on
// M(q) q'' = tau_gravity(q) from the model's own kinematics; a block on a clamped CustomJoint slider down a
// slope, against s = g sin(slope) t^2 / 2 until it stops at its range; a tibia on Rajagopal's walker knee (a
// screw joint: one coordinate, three rotations, three translations) against its RK4 reference.
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../src/model/kinematics/forward.ts';
import { coordinateVector, kinematicTree } from '../../src/model/kinematics/tree.ts';
import * as m3 from '../../src/model/math/mat3.ts';
import { transformPoint, transformVector } from '../../src/model/math/transform.ts';
import { type Vec3, vec3 } from '../../src/model/math/vec3.ts';
import { solveSquare } from '../../src/model/multibody/coordinates.ts';
import { replaceMusclesWithDeGroote } from '../../src/model/muscle/degroote/convert.ts';
import type { AnyModel, Joint, Model, OsimFunction } from '../../src/model/schema.ts';
import {
  CONTACT_RATE_STEP,
  contactSubstepsFor,
  MAX_CONTACT_SUBSTEPS,
  ModelSimulation,
} from '../../src/sim/modelSimulation.ts';
import { loadFixtureModel } from '../helpers/model.ts';
import { customAxes, type DrivenAxis, G, syntheticModel } from '../helpers/syntheticModel.ts';

function oneJointModel(
  joint: Joint,
  coordinate: Model['coordinates'][number],
  body: Model['bodies'][number],
): Model {
  return syntheticModel({ bodies: [body], joints: [joint], coordinates: [coordinate] });
}

/** A CustomJoint's axes with axis `driven` along `axis` by f of coordinate q, the others held at 0. */
function axes(driven: number, axis: [number, number, number], f: OsimFunction): Joint['spatialTransform'] {
  const entries: (DrivenAxis | null)[] = [null, null, null, null, null, null];
  entries[driven] = { coordinate: 'q', function: f, axis };
  return customAxes(entries);
}

/**
 * A one-body model's motion from its own equations (Lagrange, every term from the model's forward kinematics by
 * central differences): M(q) q'' = -dV/dq - C(q, q'), integrated by RK4 at 1 ms; q every 20 ms for 1 s.
 */
function lagrangeReference(model: Model, q0: number[]): number[][] {
  const tree = kinematicTree(model);
  const body = model.bodies[0]!;
  const n = q0.length;
  const h = 1e-5;
  const [xx, yy, zz, xy, xz, yz] = body.inertia;
  const at = (q: number[]) => {
    const pose = solveTree(tree, q).bodies[1]!;
    return { com: transformPoint(pose, vec3(...body.massCenter)), r: pose.rotation };
  };
  const shifted = (q: number[], k: number, d: number) => q.map((v, i) => (i === k ? v + d : v));
  const mass = (q: number[]): number[][] => {
    const here = at(q);
    const jv: Vec3[] = [];
    const jw: Vec3[] = [];
    for (let k = 0; k < n; k++) {
      const a = at(shifted(q, k, h));
      const b = at(shifted(q, k, -h));
      jv.push(
        vec3((a.com.x - b.com.x) / (2 * h), (a.com.y - b.com.y) / (2 * h), (a.com.z - b.com.z) / (2 * h)),
      );
      const d = a.r.map((v, i) => (v - b.r[i]!) / (2 * h));
      const r = here.r;
      // W = dR R^T in ground; w = (W32, W13, W21), then in the body frame (R^T w).
      const W = (i: number, m: number) =>
        d[3 * i]! * r[3 * m]! + d[3 * i + 1]! * r[3 * m + 1]! + d[3 * i + 2]! * r[3 * m + 2]!;
      const wg = vec3(W(2, 1), W(0, 2), W(1, 0));
      jw.push(
        vec3(
          r[0]! * wg.x + r[3]! * wg.y + r[6]! * wg.z,
          r[1]! * wg.x + r[4]! * wg.y + r[7]! * wg.z,
          r[2]! * wg.x + r[5]! * wg.y + r[8]! * wg.z,
        ),
      );
    }
    const I = (w: Vec3) =>
      vec3(xx * w.x + xy * w.y + xz * w.z, xy * w.x + yy * w.y + yz * w.z, xz * w.x + yz * w.y + zz * w.z);
    return jv.map((vi, i) =>
      jv.map((vk, k) => {
        const Iw = I(jw[k]!);
        return (
          body.mass * (vi.x * vk.x + vi.y * vk.y + vi.z * vk.z) +
          jw[i]!.x * Iw.x +
          jw[i]!.y * Iw.y +
          jw[i]!.z * Iw.z
        );
      }),
    );
  };
  const accel = (q: number[], v: number[]): number[] => {
    const M = mass(q);
    const dM = q.map((_, k) => {
      const a = mass(shifted(q, k, h));
      const b = mass(shifted(q, k, -h));
      return a.map((row, i) => row.map((x, m) => (x - b[i]![m]!) / (2 * h)));
    });
    const rhs = q.map((_, i) => {
      const g = (-body.mass * G * (at(shifted(q, i, h)).com.y - at(shifted(q, i, -h)).com.y)) / (2 * h);
      let c = 0;
      for (let j = 0; j < n; j++)
        for (let k = 0; k < n; k++) c += (dM[k]![i]![j]! - 0.5 * dM[i]![j]![k]!) * v[j]! * v[k]!;
      return g - c;
    });
    return [...solveSquare(Float64Array.from(M.flat()), Float64Array.from(rhs), n)];
  };
  let q = [...q0];
  let v = q0.map(() => 0);
  const out: number[][] = [];
  const dt = 1e-3;
  const add = (a: number[], b: number[], s: number) => a.map((x, i) => x + s * b[i]!);
  for (let step = 1; step <= 1000; step++) {
    const k1q = v;
    const k1v = accel(q, v);
    const k2q = add(v, k1v, dt / 2);
    const k2v = accel(add(q, k1q, dt / 2), k2q);
    const k3q = add(v, k2v, dt / 2);
    const k3v = accel(add(q, k2q, dt / 2), k3q);
    const k4q = add(v, k3v, dt);
    const k4v = accel(add(q, k3q, dt), k4q);
    q = q.map((x, i) => x + (dt / 6) * (k1q[i]! + 2 * k2q[i]! + 2 * k3q[i]! + k4q[i]!));
    v = v.map((x, i) => x + (dt / 6) * (k1v[i]! + 2 * k2v[i]! + 2 * k3v[i]! + k4v[i]!));
    if (step % 20 === 0) out.push([...q]);
  }
  return out;
}

/**
 * The model (one joint from ground, of this engine kind) simulated at 0.5 ms steps against its equations of motion
 * (lagrangeReference, a sample every 20 ms): the worst coordinate error (rad, m).
 */
async function worstOnOneJoint(model: Model, reference: number[][], kind: string): Promise<number> {
  const sim = await ModelSimulation.create(model, { dt: 0.0005 });
  expect(sim.description.joints.map((j) => j.kind)).toEqual([kind]);
  let worst = 0;
  for (const want of reference) {
    sim.step(40);
    const got = sim.coordinates();
    for (let i = 0; i < want.length; i++) worst = Math.max(worst, Math.abs(got[i]! - want[i]!));
  }
  sim.free();
  return worst;
}

/** A block of this mass on a slider (coordinate q, range +-1 m) along a slope of this angle, 0.5 m above ground. */
function blockOnSlope(slope: number, mass: number): Model {
  return oneJointModel(
    {
      name: 'slider',
      type: 'CustomJoint',
      parent: 'ground',
      child: 'block',
      parentFrame: { translation: [0, 0.5, 0], orientation: [0, 0, slope] },
      childFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
      spatialTransform: axes(3, [1, 0, 0], { type: 'linear', coefficients: [1, 0] }),
    },
    {
      name: 'q',
      joint: 'slider',
      motionType: 'translational',
      defaultValue: 0,
      range: [-1, 1],
      clamped: false,
      locked: false,
    },
    { name: 'block', mass, massCenter: [0, 0, 0], inertia: [0.1, 0.1, 0.1, 0, 0, 0] },
  );
}

/**
 * A 2 kg plate (its centre of mass off its origin, a full inertia) on one CustomJoint from ground, its frames
 * turned, the joint's coordinates given as (name, motion type, default value), unclamped.
 */
function plateOnCustomJoint(
  spatialTransform: Joint['spatialTransform'],
  coordinates: readonly [string, 'rotational' | 'translational', number][],
): Model {
  return syntheticModel({
    bodies: [
      {
        name: 'plate',
        mass: 2,
        massCenter: [0.1, -0.05, 0.03],
        inertia: [0.03, 0.02, 0.04, 0.002, 0, 0.001],
      },
    ],
    joints: [
      {
        name: 'plane',
        type: 'CustomJoint',
        parent: 'ground',
        child: 'plate',
        parentFrame: { translation: [0, 1, 0], orientation: [0.5, 0.2, 0.1] },
        childFrame: { translation: [0.02, 0, 0], orientation: [0, 0, 0.3] },
        spatialTransform,
      },
    ],
    coordinates: coordinates.map(([name, motionType, defaultValue]) => ({
      name,
      joint: 'plane',
      motionType,
      defaultValue,
      range: [-10, 10] as [number, number],
      clamped: false,
      locked: false,
    })),
  });
}

/**
 * subject_walk_scaled's right knee and tibia, the femur held: the knee's parent frame on ground, turned 1.2 rad
 * back about the knee's first axis so the tibia hangs at knee_angle_r ~1.2, within the range the knee's
 * polynomials are made for (0..2.44 rad).
 */
function walkerKneePendulum(coordinate: Partial<Model['coordinates'][number]>): Model {
  const walk = loadFixtureModel('subject_walk_scaled');
  const knee = walk.joints.find((j) => j.name === 'walker_knee_r')! as Joint;
  const [a, b, c] = knee.parentFrame.orientation;
  const turned = m3.multiply(
    m3.multiply(
      m3.multiply(m3.fromAxisAngle(vec3(1, 0, 0), a), m3.fromAxisAngle(vec3(0, 1, 0), b)),
      m3.fromAxisAngle(vec3(0, 0, 1), c),
    ),
    m3.fromAxisAngle(vec3(1, 0, 0), -1.2),
  );
  // Body-fixed x-y-z angles of the turned frame: R = Rx(a) Ry(b) Rz(c).
  const orientation: [number, number, number] = [
    Math.atan2(-turned[5]!, turned[8]!),
    Math.asin(turned[2]!),
    Math.atan2(-turned[1]!, turned[0]!),
  ];
  const tibia = walk.bodies.find((x) => x.name === 'tibia_r')!;
  return oneJointModel(
    { ...knee, parent: 'ground', parentFrame: { translation: [0, 1, 0], orientation } },
    { ...walk.coordinates.find((x) => x.name === 'knee_angle_r')!, ...coordinate },
    tibia,
  );
}

describe('model simulation', () => {
  it('swings a pendulum on a turned, geared CustomJoint hinge as its equations of motion do', async () => {
    const model = oneJointModel(
      {
        name: 'hinge',
        type: 'CustomJoint',
        parent: 'ground',
        child: 'rod',
        parentFrame: { translation: [0.1, 1, -0.2], orientation: [0.3, -0.2, 0.5] },
        childFrame: { translation: [0, 0.05, 0.02], orientation: [0.1, 0.4, -0.3] },
        spatialTransform: axes(1, [0.2, 0.9, 0.3], { type: 'linear', coefficients: [2, 0.1] }),
      },
      {
        name: 'q',
        joint: 'hinge',
        motionType: 'rotational',
        defaultValue: 0.4,
        range: [-3, 3],
        clamped: false,
        locked: false,
      },
      {
        name: 'rod',
        mass: 2,
        massCenter: [0.05, -0.4, 0.03],
        inertia: [0.03, 0.01, 0.025, 0.002, -0.001, 0.003],
      },
    );
    const sims = await Promise.all([0.002, 0.0005].map((dt) => ModelSimulation.create(model, { dt })));
    expect(sims[0]!.description.joints.map((j) => j.kind)).toEqual(['revolute']);
    // Reference: M(q) q'' = -dV/dq with M and V from the model's forward kinematics (central differences).
    const tree = kinematicTree(model);
    const body = model.bodies[0]!;
    const com = (q: number) => transformPoint(solveTree(tree, [q]).bodies[1]!, vec3(...body.massCenter));
    const h = 1e-6;
    const mass = (q: number) => {
      const a = solveTree(tree, [q + h]).bodies[1]!;
      const b = solveTree(tree, [q - h]).bodies[1]!;
      const dc = vec3(
        (com(q + h).x - com(q - h).x) / (2 * h),
        (com(q + h).y - com(q - h).y) / (2 * h),
        (com(q + h).z - com(q - h).z) / (2 * h),
      );
      // Angular velocity per unit rate, in the body frame: from R(q+h) R(q-h)^T.
      const r = solveTree(tree, [q]).bodies[1]!.rotation;
      const d = a.rotation.map((v, i) => (v - b.rotation[i]!) / (2 * h));
      // W = dR R^T (skew), w = (W32, W13, W21) in ground, then into the body frame.
      const W = (i: number, k: number) =>
        d[3 * i]! * r[3 * k]! + d[3 * i + 1]! * r[3 * k + 1]! + d[3 * i + 2]! * r[3 * k + 2]!;
      const wg = vec3(W(2, 1), W(0, 2), W(1, 0));
      const w = transformVector(
        {
          rotation: [r[0]!, r[3]!, r[6]!, r[1]!, r[4]!, r[7]!, r[2]!, r[5]!, r[8]!],
          translation: vec3(0, 0, 0),
        },
        wg,
      );
      const [xx, yy, zz, xy, xz, yz] = body.inertia;
      const Iw = vec3(
        xx * w.x + xy * w.y + xz * w.z,
        xy * w.x + yy * w.y + yz * w.z,
        xz * w.x + yz * w.y + zz * w.z,
      );
      return body.mass * (dc.x * dc.x + dc.y * dc.y + dc.z * dc.z) + w.x * Iw.x + w.y * Iw.y + w.z * Iw.z;
    };
    const tau = (q: number) => (-body.mass * G * (com(q + h).y - com(q - h).y)) / (2 * h);
    const accel = (q: number) => tau(q) / mass(q);
    let q = 0.4;
    let v = 0;
    const dt = 1e-3;
    const reference: number[] = [];
    for (let s = 1; s <= 1000; s++) {
      const k1q = v;
      const k1v = accel(q);
      const k2q = v + (dt / 2) * k1v;
      const k2v = accel(q + (dt / 2) * k1q);
      const k3q = v + (dt / 2) * k2v;
      const k3v = accel(q + (dt / 2) * k2q);
      const k4q = v + dt * k3v;
      const k4v = accel(q + dt * k3q);
      q += (dt / 6) * (k1q + 2 * k2q + 2 * k3q + k4q);
      v += (dt / 6) * (k1v + 2 * k2v + 2 * k3v + k4v);
      if (s % 20 === 0) reference.push(q);
    }
    const worst = sims.map((sim) => {
      let w = 0;
      for (const want of reference) {
        sim.step(Math.round(0.02 / sim.dt));
        w = Math.max(w, Math.abs(sim.coordinates()[0]! - want));
      }
      sim.free();
      return w;
    });
    expect(Math.max(...reference) - Math.min(...reference)).toBeGreaterThan(0.6);
    // Rapier's first-order step: measured 5.7e-3 rad worst over 1 s at 2 ms, 1.4e-3 at 0.5 ms (dt / 4, error / 4).
    expect(worst[0]).toBeLessThan(6.5e-3);
    expect(worst[1]).toBeLessThan(1.6e-3);
  });

  it('swings a body on a two-axis CustomJoint (a universal joint) as its equations of motion do', async () => {
    const spatialTransform = axes(0, [1, 0, 0], { type: 'linear', coefficients: [1, 0] });
    spatialTransform[1] = {
      name: 'rotation2',
      axis: [0.1, 1, 0.2],
      coordinates: ['b'],
      function: { type: 'linear', coefficients: [1, 0] },
    };
    const base = oneJointModel(
      {
        name: 'cross',
        type: 'CustomJoint',
        parent: 'ground',
        child: 'rod',
        parentFrame: { translation: [0, 1, 0], orientation: [0.2, 0.1, -0.3] },
        childFrame: { translation: [0, 0.02, 0], orientation: [0, 0.3, 0] },
        spatialTransform,
      },
      {
        name: 'q',
        joint: 'cross',
        motionType: 'rotational',
        defaultValue: 0.5,
        range: [-3, 3],
        clamped: false,
        locked: false,
      },
      {
        name: 'rod',
        mass: 1.5,
        massCenter: [0.04, -0.35, 0.05],
        inertia: [0.02, 0.008, 0.018, 0.001, 0, 0.002],
      },
    );
    const model: Model = {
      ...base,
      coordinates: [
        ...base.coordinates,
        {
          name: 'b',
          joint: 'cross',
          motionType: 'rotational',
          defaultValue: -0.4,
          range: [-3, 3],
          clamped: false,
          locked: false,
        },
      ],
    };
    const reference = lagrangeReference(model, [0.5, -0.4]);
    const worst = await Promise.all(
      [0.002, 0.0005].map(async (dt) => {
        const sim = await ModelSimulation.create(model, { dt });
        expect(sim.description.joints.map((j) => j.kind)).toEqual(['universal']);
        let w = 0;
        for (const want of reference) {
          sim.step(Math.round(0.02 / dt));
          const got = sim.coordinates();
          w = Math.max(w, Math.abs(got[0]! - want[0]!), Math.abs(got[1]! - want[1]!));
        }
        sim.free();
        return w;
      }),
    );
    expect(
      Math.max(...reference.map((r) => r[1]!)) - Math.min(...reference.map((r) => r[1]!)),
    ).toBeGreaterThan(0.5);
    // First order in the step, as the hinge: measured 0.053 rad worst over 1 s at 2 ms, 0.013 at 0.5 ms.
    expect(worst[0]).toBeLessThan(0.06);
    expect(worst[1]).toBeLessThan(0.015);
  });

  it("swings a point mass (inertia 0, as OpenSim's pendulum models have) on a hinge as its equations of motion do", async () => {
    const model = oneJointModel(
      {
        name: 'hinge',
        type: 'CustomJoint',
        parent: 'ground',
        child: 'bob',
        parentFrame: { translation: [0, 1, 0], orientation: [0, 0, 0] },
        childFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
        spatialTransform: axes(0, [0, 0, 1], { type: 'linear', coefficients: [1, 0] }),
      },
      {
        name: 'q',
        joint: 'hinge',
        motionType: 'rotational',
        defaultValue: 0.6,
        range: [-3, 3],
        clamped: false,
        locked: false,
      },
      { name: 'bob', mass: 1, massCenter: [0, -0.5, 0], inertia: [0, 0, 0, 0, 0, 0] },
    );
    const reference = lagrangeReference(model, [0.6]);
    const sim = await ModelSimulation.create(model, { dt: 0.002 });
    let worst = 0;
    for (const want of reference) {
      sim.step(10);
      worst = Math.max(worst, Math.abs(sim.coordinates()[0]! - want[0]!));
    }
    sim.free();
    expect(Math.min(...reference.map((r) => r[0]!))).toBeLessThan(-0.5);
    // Measured 4.5e-4 rad worst over 1 s; before engineInertia.ts the moments of zero locked the bob at 0.6 rad.
    expect(worst).toBeLessThan(6e-4);
  });

  it('moves a body on a tilted planar CustomJoint (one rotation, two translations) as its equations of motion do', async () => {
    const linear = (k: number): OsimFunction => ({ type: 'linear', coefficients: [k, 0] });
    // Translations along x and a skew in-plane axis (normal to the rotation axis z), one geared 2:1; the plane
    // tilted so gravity has a part normal to it, which the engine joint's locked axes must carry.
    const spatialTransform = customAxes([
      null,
      null,
      { coordinate: 'q', function: linear(1) },
      { coordinate: 'x', function: linear(2) },
      { coordinate: 'y', function: linear(1), axis: [0.6, 0.8, 0] },
      null,
    ]);
    const model = plateOnCustomJoint(spatialTransform, [
      ['q', 'rotational', 0.3],
      ['x', 'translational', 0.1],
      ['y', 'translational', -0.2],
    ]);
    const reference = lagrangeReference(model, [0.3, 0.1, -0.2]);
    const worst = await worstOnOneJoint(model, reference, 'planar');
    // It falls along the plane (gravity's in-plane part): y goes from -0.2 to -5.49 in 1 s, q stays at 0.3.
    expect(Math.abs(reference.at(-1)![2]! - -0.2)).toBeGreaterThan(1);
    // Measured 9.1e-4 (m; rad for q) worst over 1 s at 0.5 ms (first order in the step).
    expect(worst).toBeLessThan(1e-3);
  });

  it('moves a body on a CustomJoint of three rotations and two translations (a ball in a tilted plane) as its equations of motion do', async () => {
    const linear = (k: number): OsimFunction => ({ type: 'linear', coefficients: [k, 0] });
    // The plane's normal force acts at the joint's origin, off the centre of mass: gravity turns the body about
    // all three axes as it slides down the tilted plane.
    const spatialTransform = customAxes([
      { coordinate: 'a', function: linear(1) },
      { coordinate: 'b', function: linear(1) },
      { coordinate: 'c', function: linear(1) },
      { coordinate: 'x', function: linear(2) },
      { coordinate: 'y', function: linear(1), axis: [0.6, 0.8, 0] },
      null,
    ]);
    const model = plateOnCustomJoint(spatialTransform, [
      ['a', 'rotational', 0.3],
      ['b', 'rotational', -0.2],
      ['c', 'rotational', 0.1],
      ['x', 'translational', 0.1],
      ['y', 'translational', -0.2],
    ]);
    const start = [0.3, -0.2, 0.1, 0.1, -0.2];
    const reference = lagrangeReference(model, start);
    const worst = await worstOnOneJoint(model, reference, 'ballInPlane');
    // It turns and slides: every coordinate moves.
    for (let i = 0; i < 5; i++) expect(Math.abs(reference.at(-1)![i]! - start[i]!)).toBeGreaterThan(0.05);
    // Measured 2.0e-3 (rad) worst over 1 s at 0.5 ms (1.4e-3 at 0.25 ms), a turning through 5.8 rad.
    expect(worst).toBeLessThan(2.5e-3);
  });

  it('moves a body on a CustomJoint of one rotation and three translations (a floating hinge) as its equations of motion do', async () => {
    const linear = (k: number): OsimFunction => ({ type: 'linear', coefficients: [k, 0] });
    // Skewed translation axes, one geared 2:1, the rotation axis tilted: the body falls with its joint origin off
    // its centre of mass.
    const spatialTransform = customAxes([
      { coordinate: 'q', function: linear(1), axis: [0.2, 0.3, 0.9] },
      null,
      null,
      { coordinate: 'x', function: linear(2) },
      { coordinate: 'y', function: linear(1), axis: [0.6, 0.8, 0] },
      { coordinate: 'z', function: linear(1), axis: [0, 0.3, 0.95] },
    ]);
    const model = plateOnCustomJoint(spatialTransform, [
      ['q', 'rotational', 0.3],
      ['x', 'translational', 0.1],
      ['y', 'translational', -0.2],
      ['z', 'translational', 0.05],
    ]);
    const start = [0.3, 0.1, -0.2, 0.05];
    const reference = lagrangeReference(model, start);
    const worst = await worstOnOneJoint(model, reference, 'floatingHinge');
    // It falls: every translation moves by more than 0.5 m in 1 s; the turn stays (gravity has no moment about
    // the centre of mass: the reference's q moves 1.5e-11 rad), which the engine's locked turns must keep.
    for (let i = 1; i < 4; i++) expect(Math.abs(reference.at(-1)![i]! - start[i]!)).toBeGreaterThan(0.5);
    // Measured 1.09e-3 (m; rad for q) worst over 1 s at 0.5 ms (first order in the step).
    expect(worst).toBeLessThan(1.3e-3);
  });

  it("swings a tibia on Rajagopal's walker knee (one coordinate turning three axes, sliding along three) as its equations of motion do", async () => {
    const model = walkerKneePendulum({ defaultValue: 0.5, clamped: false });
    const reference = lagrangeReference(model, [0.5]);
    const tree = kinematicTree(model);
    const results = await Promise.all(
      [0.002, 0.0005].map(async (dt) => {
        const sim = await ModelSimulation.create(model, { dt });
        expect(sim.description.joints.map((j) => j.kind)).toEqual(['screw']);
        let worst = 0;
        let pose = 0;
        const at = new Float64Array(7);
        for (const want of reference) {
          sim.step(Math.round(0.02 / dt));
          const got = sim.coordinates()[0]!;
          worst = Math.max(worst, Math.abs(got - want[0]!));
          // The tibia where the knee's own transform puts it at the coordinate read back.
          const expected = solveTree(tree, [got]).bodies[1]!;
          sim.bodyTransforms(at);
          pose = Math.max(
            pose,
            Math.hypot(
              at[0]! - expected.translation.x,
              at[1]! - expected.translation.y,
              at[2]! - expected.translation.z,
            ),
          );
        }
        sim.free();
        return { worst, pose };
      }),
    );
    const qs = reference.map((r) => r[0]!);
    expect(Math.min(...qs)).toBeGreaterThan(0);
    expect(Math.max(...qs) - Math.min(...qs)).toBeGreaterThan(1);
    // Measured over 1 s (swinging 0.51..2.03 rad): 1.88e-3 rad worst at 2 ms, 0.96e-3 at 0.5 ms; the tibia
    // within 6.9 and 1.7 micrometres of where the knee's transform puts it at the angle read back.
    expect(results[0]!.worst).toBeLessThan(2.2e-3);
    expect(results[1]!.worst).toBeLessThan(1.1e-3);
    expect(results[0]!.pose).toBeLessThan(8e-6);
    expect(results[1]!.pose).toBeLessThan(2e-6);
  });

  it("stops the walker knee's swing at its clamped range's bound", async () => {
    // From 1.8 rad the tibia swings down past 0.9 rad; clamped to 0.9..2.44 it stops there.
    const lowest = async (clamped: boolean) => {
      const sim = await ModelSimulation.create(
        walkerKneePendulum({ defaultValue: 1.8, range: [0.9, 2.44], clamped }),
      );
      let low = Number.POSITIVE_INFINITY;
      for (let s = 0; s < 500; s++) {
        sim.step(1);
        low = Math.min(low, sim.coordinates()[0]!);
      }
      sim.free();
      return low;
    };
    const free = await lowest(false);
    const held = await lowest(true);
    // Measured over 1 s: 0.731 rad at its lowest unclamped, 0.9000032 clamped (the screw's limits, re-aimed with
    // its axis every step, hold the bound).
    expect(free).toBeLessThan(0.75);
    expect(held).toBeGreaterThan(0.8999);
    expect(held).toBeLessThan(0.901);
  });

  it('slides a block down a CustomJoint slider on a slope until its clamped range stops it', async () => {
    const slope = 0.5;
    const model = oneJointModel(
      {
        name: 'slider',
        type: 'CustomJoint',
        parent: 'ground',
        child: 'block',
        parentFrame: { translation: [0, 0.5, 0], orientation: [0, 0, slope] },
        childFrame: { translation: [0, -0.05, 0], orientation: [0, 1.5708, 0] },
        spatialTransform: axes(3, [1, 0, 0], { type: 'linear', coefficients: [1, 0] }),
      },
      {
        name: 'q',
        joint: 'slider',
        motionType: 'translational',
        defaultValue: 0,
        range: [-0.2, 0.1],
        clamped: true,
        locked: false,
      },
      { name: 'block', mass: 3, massCenter: [0, 0, 0], inertia: [0.1, 0.1, 0.1, 0, 0, 0] },
    );
    const sim = await ModelSimulation.create(model);
    expect(sim.description.joints.map((j) => j.kind)).toEqual(['prismatic']);
    let worst = 0;
    for (let s = 1; s <= 100; s++) {
      sim.step(1);
      // Down the slope (x of F points up it): Rapier's substeps (4 a step) of symplectic Euler put the block at
      // exactly s = -g sin(slope) t (t + dt / 4) / 2.
      const want = -0.5 * G * Math.sin(slope) * sim.time * (sim.time + sim.dt / 4);
      worst = Math.max(worst, Math.abs(sim.coordinates()[0]! - want));
    }
    // Rapier keeps body poses in f32: a few 1e-8 m at 0.5 m, summed over the steps.
    expect(worst).toBeLessThan(3e-6);
    sim.step(400);
    expect(Math.abs(sim.coordinates()[0]! + 0.2)).toBeLessThan(2e-4);
    sim.free();
    // As OpenSim's forward dynamics, without the limit: the block slides on past -0.2 m.
    const unlimited = await ModelSimulation.create(model, { limitClamped: false });
    expect(unlimited.description.joints[0]!.limits).toBeNull();
    unlimited.step(500);
    expect(unlimited.coordinates()[0]!).toBeLessThan(-1);
    unlimited.free();
  });

  it("holds the block on its slope with a CoordinateActuator's generalized force, and half of it half-slides", async () => {
    const slope = 0.3;
    const mass = 3;
    const base = blockOnSlope(slope, mass);
    const model: AnyModel = {
      ...base,
      actuators: [
        {
          name: 'push',
          coordinate: 'q',
          optimalForce: mass * G * Math.sin(slope),
          minControl: 0,
          maxControl: 1,
        },
      ],
    };
    const held = await ModelSimulation.create(model, { excitations: { push: 1 } });
    expect(held.actuatorNames).toEqual(['push']);
    held.step(500);
    // The actuator's force and gravity along the slope cancel in every substep (held forces, bodyIO.ts).
    expect(Math.abs(held.coordinates()[0]!)).toBeLessThan(1e-9);
    held.setExcitation('push', 7);
    expect(held.controls[0]).toBe(1);
    held.free();
    const half = await ModelSimulation.create(model, { excitations: { push: 0.5 } });
    half.step(100);
    const want = -0.25 * G * Math.sin(slope) * half.time * (half.time + half.dt / 4);
    expect(Math.abs(half.coordinates()[0]! - want)).toBeLessThan(3e-6);
    half.free();
  });

  it('holds the block on its slope with a PointActuator along it, its control held within its bounds', async () => {
    const slope = 0.3;
    const mass = 3;
    const model: AnyModel = {
      ...blockOnSlope(slope, mass),
      // Up the slope in the block's frame (its x: the slider's axis), at its centre of mass.
      bodyActuators: [
        {
          kind: 'point',
          name: 'lift',
          body: 'block',
          point: [0, 0, 0],
          pointIsGlobal: false,
          direction: [2, 0, 0],
          forceIsGlobal: false,
          optimalForce: mass * G * Math.sin(slope),
          minControl: 0,
          maxControl: 1,
        },
      ],
    };
    const held = await ModelSimulation.create(model, { excitations: { lift: 1 } });
    expect(held.actuatorNames).toEqual(['lift']);
    held.step(500);
    // The actuator's force (along the block's x, read back from its pose) and gravity along the slope cancel:
    // measured 1.3e-12 m after 1 s.
    expect(Math.abs(held.coordinates()[0]!)).toBeLessThan(1e-10);
    held.setExcitation('lift', 7);
    expect(held.controls[0]).toBe(1);
    held.setExcitation('lift', -1);
    expect(held.controls[0]).toBe(0);
    held.free();
  });

  it("holds a rod still under the torque that balances its weight and a coupler's follower's on it", async () => {
    // A rod on a pin (q), and on it a cam turning and sliding by b, which a coupler ties to q: b = 2 (0.25 q).
    // The cam is a follower: its weight reaches q on the rod (rigidly) and through the coupler (b' = 0.5).
    const base = oneJointModel(
      {
        name: 'pin',
        type: 'CustomJoint',
        parent: 'ground',
        child: 'rod',
        parentFrame: { translation: [0, 1, 0], orientation: [0, 0, 0] },
        childFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
        spatialTransform: axes(2, [0, 0, 1], { type: 'linear', coefficients: [1, 0] }),
      },
      {
        name: 'q',
        joint: 'pin',
        motionType: 'rotational',
        defaultValue: 0.3,
        range: [-3, 3],
        clamped: false,
        locked: false,
      },
      { name: 'rod', mass: 2, massCenter: [0.3, 0, 0], inertia: [0.01, 0.01, 0.06, 0, 0, 0] },
    );
    const cam = axes(2, [0, 0, 1], { type: 'linear', coefficients: [1, 0] }).map((a) =>
      a.name === 'rotation3' ? { ...a, coordinates: ['b'] } : a,
    );
    cam[4] = {
      name: 'translation2',
      axis: [0, 1, 0],
      coordinates: ['b'],
      function: { type: 'linear', coefficients: [0.1, 0] },
    };
    const model: AnyModel = {
      ...base,
      bodies: [
        ...base.bodies,
        { name: 'cam', mass: 1.5, massCenter: [0.15, 0.02, 0], inertia: [0.002, 0.002, 0.004, 0, 0, 0] },
      ],
      joints: [
        ...base.joints,
        {
          name: 'cam_joint',
          type: 'CustomJoint',
          parent: 'rod',
          child: 'cam',
          parentFrame: { translation: [0.5, 0, 0], orientation: [0, 0, 0] },
          childFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
          spatialTransform: cam,
        },
      ],
      coordinates: [
        ...base.coordinates,
        {
          name: 'b',
          joint: 'cam_joint',
          motionType: 'rotational',
          defaultValue: 0,
          range: [-3, 3],
          clamped: false,
          locked: false,
        },
      ],
      constraints: [
        {
          name: 'gear',
          independent: 'q',
          dependent: 'b',
          function: { type: 'linear', coefficients: [0.25, 0] },
          scaleFactor: 2,
        },
      ],
    };
    // dV/dq at q0 = 0.3 from the model's own kinematics: both weights, the cam's where the coupler puts it.
    const tree = kinematicTree(model);
    const height = (q: number) => {
      const poses = solveTree(tree, coordinateVector(tree, { q })).bodies;
      return model.bodies.reduce(
        (v, b, i) => v + b.mass * G * transformPoint(poses[i + 1]!, vec3(...b.massCenter)).y,
        0,
      );
    };
    const h = 1e-6;
    const torque = (height(0.3 + h) - height(0.3 - h)) / (2 * h);
    const rodOnly = (q: number) => {
      const pose = solveTree(tree, coordinateVector(tree, { q })).bodies[1]!;
      return 2 * G * transformPoint(pose, vec3(0.3, 0, 0)).y;
    };
    const rodTorque = (rodOnly(0.3 + h) - rodOnly(0.3 - h)) / (2 * h);
    const drift = async (optimalForce: number) => {
      const sim = await ModelSimulation.create(
        {
          ...model,
          actuators: [{ name: 'hold', coordinate: 'q', optimalForce, minControl: 0, maxControl: 1 }],
        },
        { excitations: { hold: 1 } },
      );
      expect(sim.bodyNames.map((n, i) => `${n}:${sim.description.bodies[i]!.follows}`)).toEqual([
        'rod:-1',
        'cam:0',
      ]);
      sim.step(250);
      const q = sim.coordinates();
      sim.free();
      // b follows q through the coupler.
      expect(q[1]).toBe(2 * 0.25 * q[0]!);
      return Math.abs(q[0]! - 0.3);
    };
    const held = await drift(torque);
    const without = await drift(rodTorque);
    // Measured over 0.5 s: 1.0e-8 rad with both weights balanced (16.07 N m); balancing the rod's alone
    // (5.62 N m) lets the cam's weight turn it 1.51 rad.
    expect(held).toBeLessThan(2e-8);
    expect(without).toBeGreaterThan(1);
  });

  it("holds gait2354's locked coordinates and its root when asked, starting where the file says", async () => {
    const model = loadFixtureModel('gait2354_simbody');
    const root = ['pelvis_tilt', 'pelvis_list', 'pelvis_rotation', 'pelvis_tx', 'pelvis_ty', 'pelvis_tz'];
    const sim = await ModelSimulation.create(model, { hold: root, excitations: { soleus_r: 0.5 } });
    expect(sim.coordinateNames).toEqual(model.coordinates.map((c) => c.name));
    const q0 = sim.coordinates();
    expect([...q0]).toEqual(model.coordinates.map((c) => c.defaultValue));
    sim.step(100);
    const q = sim.coordinates();
    for (let i = 0; i < 6; i++) expect(q[i]).toBe(q0[i]);
    // The soleus plantarflexes the right ankle (negative in OpenSim's sign).
    expect(q[sim.coordinateNames.indexOf('ankle_angle_r')]!).toBeLessThan(-0.05);
    // Its fibers shorten from their start as it pulls; the others' stay within their MTU's reach.
    const soleus = sim.muscleNames.indexOf('soleus_r');
    const fibers = sim.fiberLengths();
    const optimal = model.muscles.map((m) => m.optimalFiberLength);
    expect(fibers[soleus]!).toBeLessThan(optimal[soleus]!);
    for (let m = 0; m < fibers.length; m++) expect(fibers[m]!).toBeGreaterThan(0.2 * optimal[m]!);
    expect(() => sim.setExcitation('nope', 1)).toThrow(/unknown muscle or actuator nope/);
    sim.free();
  });

  it("runs a model file's own muscles of another class as it runs them given (De Groote gait2354)", async () => {
    const model = loadFixtureModel('gait2354_simbody');
    const own = replaceMusclesWithDeGroote(model);
    const root = ['pelvis_tilt', 'pelvis_list', 'pelvis_rotation', 'pelvis_tx', 'pelvis_ty', 'pelvis_tz'];
    const trajectory = async (m: AnyModel, muscles?: AnyModel['muscles']): Promise<number[]> => {
      const sim = await ModelSimulation.create(m, { hold: root, excitations: { soleus_r: 0.5 }, muscles });
      // 50 ms: the foot hangs free, and the soleus swings it past its (unclamped) +-90 deg range within 0.2 s.
      sim.step(25);
      const out = [...sim.coordinates(), ...sim.activations(), ...sim.forces()];
      sim.free();
      return out;
    };
    const a = await trajectory(own);
    expect(a).toEqual(await trajectory(model, own.muscles));
    // Its own class, not Thelen's: the same excitation moves the ankle otherwise.
    const thelen = await trajectory(model);
    const ankle = model.coordinates.findIndex((c) => c.name === 'ankle_angle_r');
    expect(a[ankle]!).toBeLessThan(-0.05);
    expect(a[ankle]).not.toBe(thelen[ankle]);
  });

  it("refuses a bushing on a coupler's follower (its engine velocity is not its motion), takes a spring there", async () => {
    const squat = loadFixtureModel('squatToStand_3dof9musc');
    const zero: [number, number, number] = [0, 0, 0];
    const frame = { translation: zero, orientation: zero };
    const bushing = {
      name: 'b',
      body1: 'tibia_r',
      frame1: frame,
      body2: 'patella_r',
      frame2: frame,
      rotationalStiffness: zero,
      translationalStiffness: [10, 10, 10] as [number, number, number],
      rotationalDamping: zero,
      translationalDamping: zero,
    };
    await expect(ModelSimulation.create({ ...squat, bushings: [bushing] })).rejects.toThrow(
      'BushingForce b on patella_r, which a coupler poses, is not supported',
    );
    const spring = {
      name: 's',
      body1: 'ground',
      body2: 'patella_r',
      point1: zero,
      point2: zero,
      stiffness: 1,
      restLength: 0,
    };
    const sim = await ModelSimulation.create({ ...squat, springs: [spring] });
    sim.step(10);
    expect(sim.coordinates().every(Number.isFinite)).toBe(true);
    sim.free();
  });
});

describe('contactSubstepsFor', () => {
  it('keeps the contacts rate times an engine step within CONTACT_RATE_STEP, 16 at the least, 1024 at the most', () => {
    expect(contactSubstepsFor(0, 0.002, 16)).toBe(16);
    expect(contactSubstepsFor(8000 * CONTACT_RATE_STEP, 0.002, 16)).toBe(16);
    // 10 000 /s over 2 ms: 20 engine steps of 0.1 ms.
    const n = contactSubstepsFor(10_000 * CONTACT_RATE_STEP, 0.002, 16);
    expect(n).toBe(20);
    expect((10_000 * CONTACT_RATE_STEP * 0.002) / n).toBeLessThanOrEqual(CONTACT_RATE_STEP);
    expect(contactSubstepsFor(1e12, 0.002, 16)).toBe(MAX_CONTACT_SUBSTEPS);
    expect(contactSubstepsFor(Number.NaN, 0.002, 16)).toBe(MAX_CONTACT_SUBSTEPS);
    expect(contactSubstepsFor(Number.POSITIVE_INFINITY, 0.002, 16)).toBe(MAX_CONTACT_SUBSTEPS);
  });
});
