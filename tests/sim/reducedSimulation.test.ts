// A model in its own coordinates (src/sim/reducedSimulation.ts, src/model/multibody/treeDynamics.ts): the
// construction the Rapier one refuses (a joint moving on its own below a coupler's follower) chosen by
// createModelPlant and run; its accelerations those of the Lagrange equation on a one-joint model; its energy
// kept without forces that do work but gravity (the classical Runge-Kutta step's own loss, measured); bad
// requests refused by name.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../src/model/kinematics/forward.ts';
import { kinematicTree } from '../../src/model/kinematics/tree.ts';
import { quatToMatrix } from '../../src/model/math/quat.ts';
import { ConstructionError, describeMultibody } from '../../src/model/multibody/description.ts';
import { TreeDynamics } from '../../src/model/multibody/treeDynamics.ts';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { fromModelBody, type MassProps } from '../../src/model/ragdoll/massProps.ts';
import type { AnyModel, Model } from '../../src/model/schema.ts';
import { createModelPlant, type ModelPlant } from '../../src/sim/modelPlant.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { ReducedSimulation } from '../../src/sim/reducedSimulation.ts';
import { loadFixtureModel } from '../helpers/model.ts';
import { customAxes, G, syntheticModel } from '../helpers/syntheticModel.ts';

const coordinate = (name: string, joint: string, value: number): Model['coordinates'][number] => ({
  name,
  joint,
  motionType: 'rotational',
  defaultValue: value,
  range: [-3, 3],
  clamped: false,
  locked: false,
});

/**
 * A base turning about z on the ground (a), a follower on it turning about x and sliding along y by couplers
 * of a, and a link hinged on the follower about an oblique axis by a coordinate of its own (c): the wrist's
 * construction in miniature.
 */
function followerChain(): AnyModel {
  const linear = (slope: number, offset: number) => ({
    type: 'linear' as const,
    coefficients: [slope, offset] as [number, number],
  });
  return {
    ...syntheticModel({
      bodies: [
        {
          name: 'base',
          mass: 2,
          massCenter: [0.1, -0.2, 0.05],
          inertia: [0.03, 0.02, 0.025, 0.002, -0.001, 0.003],
        },
        {
          name: 'follower',
          mass: 0.7,
          massCenter: [0.02, -0.1, 0.01],
          inertia: [0.004, 0.006, 0.005, 0.0005, 0, -0.0004],
        },
        {
          name: 'link',
          mass: 1.1,
          massCenter: [0, -0.25, 0.04],
          inertia: [0.02, 0.004, 0.018, 0.001, 0.0007, -0.002],
        },
      ],
      joints: [
        {
          name: 'base_joint',
          type: 'CustomJoint',
          parent: 'ground',
          child: 'base',
          parentFrame: { translation: [0, 1, 0], orientation: [0.3, 0, 0] },
          childFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
          spatialTransform: customAxes([null, null, { coordinate: 'a', function: linear(1, 0) }]),
        },
        {
          name: 'follower_joint',
          type: 'CustomJoint',
          parent: 'base',
          child: 'follower',
          parentFrame: { translation: [0.05, -0.3, 0], orientation: [0, 0.2, 0] },
          childFrame: { translation: [0, 0.02, 0], orientation: [0, 0, 0.1] },
          spatialTransform: customAxes([
            { coordinate: 'f', function: linear(1, 0) },
            null,
            null,
            null,
            { coordinate: 'f', function: linear(0.03, 0) },
          ]),
        },
        {
          name: 'link_joint',
          type: 'CustomJoint',
          parent: 'follower',
          child: 'link',
          parentFrame: { translation: [0, -0.15, 0.02], orientation: [0, 0, 0] },
          childFrame: { translation: [0, 0.01, 0], orientation: [0, 0, 0] },
          spatialTransform: customAxes([{ coordinate: 'c', function: linear(1, 0), axis: [0.3, 0.2, 0.9] }]),
        },
      ],
      coordinates: [
        coordinate('a', 'base_joint', 0.9),
        coordinate('f', 'follower_joint', 0),
        coordinate('c', 'link_joint', -0.6),
      ],
    }),
    constraints: [
      {
        name: 'couple_f',
        independent: 'a',
        dependent: 'f',
        scaleFactor: 1,
        function: { type: 'linear', coefficients: [-0.6, 0.1] },
      },
    ],
  };
}

/**
 * A body's kinetic energy (J): its rotation R (row-major), its centre of mass's velocity vc and its angular
 * velocity w (ground), its mass properties.
 */
function kineticEnergy(
  R: ArrayLike<number>,
  vc: readonly number[],
  w: readonly number[],
  mp: MassProps,
): number {
  // w in the body frame: R^T w.
  const wb = [0, 1, 2].map((i) => R[i]! * w[0]! + R[3 + i]! * w[1]! + R[6 + i]! * w[2]!);
  const I = mp.inertia;
  const Iw = [0, 1, 2].map((i) => I[3 * i]! * wb[0]! + I[3 * i + 1]! * wb[1]! + I[3 * i + 2]! * wb[2]!);
  return (
    0.5 * mp.mass * (vc[0]! ** 2 + vc[1]! ** 2 + vc[2]! ** 2) +
    0.5 * (wb[0]! * Iw[0]! + wb[1]! * Iw[1]! + wb[2]! * Iw[2]!)
  );
}

/** Kinetic plus potential energy of the plant's bodies now (J). */
function energy(plant: ModelPlant, model: AnyModel): number {
  const poses = plant.bodyTransforms();
  const v = plant.bodyVelocities();
  const R = new Float64Array(9);
  let e = 0;
  plant.bodyNames.forEach((name, b) => {
    const mp = fromModelBody(model.bodies.find((x) => x.name === name)!);
    quatToMatrix(poses, 7 * b + 3, R, 0);
    const c = mp.com;
    const r = [0, 1, 2].map((i) => R[3 * i]! * c.x + R[3 * i + 1]! * c.y + R[3 * i + 2]! * c.z);
    const w = [v[6 * b + 3]!, v[6 * b + 4]!, v[6 * b + 5]!];
    const vc = [
      v[6 * b]! + w[1]! * r[2]! - w[2]! * r[1]!,
      v[6 * b + 1]! + w[2]! * r[0]! - w[0]! * r[2]!,
      v[6 * b + 2]! + w[0]! * r[1]! - w[1]! * r[0]!,
    ];
    e += kineticEnergy(R, vc, w, mp) + mp.mass * G * (poses[7 * b + 1]! + r[1]!);
  });
  return e;
}

describe('a model in its own coordinates', () => {
  it('runs the construction the Rapier one refuses: createModelPlant chooses it, and it keeps its energy', async () => {
    const model = followerChain();
    expect(() => describeMultibody(model)).toThrow(ConstructionError);
    const plant = await createModelPlant(model, { initialSpeeds: { a: 1.5, c: -2 } });
    expect(plant).toBeInstanceOf(ReducedSimulation);
    const e0 = energy(plant, model);
    let drift = 0;
    let range = 0;
    const q0 = plant.coordinates();
    for (let s = 0; s < 1000; s++) {
      plant.step(1);
      drift = Math.max(drift, Math.abs(energy(plant, model) - e0));
      const q = plant.coordinates();
      range = Math.max(range, Math.abs(q[2]! - q0[2]!));
      // The follower's coordinate follows its coupler: f = -0.6 a + 0.1.
      expect(q[1]!).toBeCloseTo(-0.6 * q[0]! + 0.1, 14);
    }
    // The link swings through more than a radian; measured: the energy within 1.50e-7 J of its start over 2 s
    // (the velocity terms' central differences: 3.7e-7 at ten times their step, 1.4e-5 at a tenth).
    expect(range).toBeGreaterThan(1);
    expect(drift).toBeLessThan(1.8e-7);
  });

  it("runs a loop in its own coordinates, its muscles' stiffness stepped stably", async () => {
    // The rod four-bar (a ConstantDistanceConstraint closing it) with its two Thelen muscles at rest, 500 N each on
    // 1 kg links: createModelPlant takes a loop without contact to the model's own coordinates. With the held
    // tensions' positions Runge-Kutta's alone (dt^2 / 2 of their acceleration) it diverged within 14 ms.
    const file = fileURLToPath(new URL('../fixtures/opensim/loops/rod_four_bar.osim', import.meta.url));
    const model = parseOsim(readFileSync(file, 'utf8'), 'rod_four_bar.osim');
    const plant = await createModelPlant(model);
    expect(plant).toBeInstanceOf(ReducedSimulation);
    plant.step(500);
    const settled = plant.coordinates();
    plant.step(500);
    const later = plant.coordinates();
    // Measured: at rest by 1 s, within 8.8e-11 rad over the next second.
    for (let i = 0; i < later.length; i++) expect(Math.abs(later[i]! - settled[i]!)).toBeLessThan(1.1e-10);
  });

  it('chooses the Rapier construction where it joins the model', async () => {
    const plant = await createModelPlant(loadFixtureModel('arm26'));
    expect(plant).toBeInstanceOf(ModelSimulation);
    plant.free();
  });

  it("takes a one-joint pendulum's accelerations from the Lagrange equation", () => {
    // A geared hinge (theta = 2 q + 0.1 about an oblique axis) on turned frames: M(q) q'' = -dV/dq - M'(q) q'^2 / 2,
    // M and V from the model's forward kinematics by central differences.
    const model = syntheticModel({
      bodies: [
        {
          name: 'rod',
          mass: 2,
          massCenter: [0.05, -0.4, 0.03],
          inertia: [0.03, 0.01, 0.025, 0.002, -0.001, 0.003],
        },
      ],
      joints: [
        {
          name: 'hinge',
          type: 'CustomJoint',
          parent: 'ground',
          child: 'rod',
          parentFrame: { translation: [0.1, 1, -0.2], orientation: [0.3, -0.2, 0.5] },
          childFrame: { translation: [0, 0.05, 0.02], orientation: [0.1, 0.4, -0.3] },
          spatialTransform: customAxes([
            null,
            { coordinate: 'q', function: { type: 'linear', coefficients: [2, 0.1] }, axis: [0.2, 0.9, 0.3] },
          ]),
        },
      ],
      coordinates: [coordinate('q', 'hinge', 0.4)],
    });
    const tree = kinematicTree(model);
    const mp = fromModelBody(model.bodies[0]!);
    const dynamics = new TreeDynamics(tree, [mp], [0], Float64Array.of(0.4), model.gravity, [], 0);
    const comY = (q: number) => {
      const X = solveTree(tree, [q]).bodies[1]!;
      const R = X.rotation;
      return X.translation.y + R[3] * mp.com.x + R[4] * mp.com.y + R[5] * mp.com.z;
    };
    const kinetic = (q: number, u: number) => {
      // T(q, u) from the plant's own body velocity is what is tested; here from poses at q +- h u.
      const h = 1e-6;
      const a = solveTree(tree, [q + h * u]).bodies[1]!;
      const b = solveTree(tree, [q - h * u]).bodies[1]!;
      const X = solveTree(tree, [q]).bodies[1]!;
      const at = (Y: typeof X) => {
        const R = Y.rotation;
        return [0, 1, 2].map(
          (i) =>
            [Y.translation.x, Y.translation.y, Y.translation.z][i]! +
            R[3 * i]! * mp.com.x +
            R[3 * i + 1]! * mp.com.y +
            R[3 * i + 2]! * mp.com.z,
        );
      };
      const vc = at(a).map((x, i) => (x - at(b)[i]!) / (2 * h));
      // w = axial(dR R^T), then in the body frame.
      const R = X.rotation;
      const D = (i: number, k: number) =>
        [0, 1, 2].reduce(
          (s, j) => s + ((a.rotation[3 * i + j]! - b.rotation[3 * i + j]!) / (2 * h)) * R[3 * k + j]!,
          0,
        );
      return kineticEnergy(R, vc, [D(2, 1), D(0, 2), D(1, 0)], mp);
    };
    const M = (q: number) => 2 * kinetic(q, 1);
    const h = 1e-4;
    let worst = 0;
    for (const [q, u] of [
      [0.4, 0],
      [-1.1, 2.5],
      [2.2, -4],
    ] as const) {
      const dV = (mp.mass * G * (comY(q + h) - comY(q - h))) / (2 * h);
      const dM = (M(q + h) - M(q - h)) / (2 * h);
      const want = (-dV - 0.5 * dM * u * u) / M(q);
      const qdd = new Float64Array(1);
      dynamics.accelerations([q], [u], [0], qdd);
      worst = Math.max(worst, Math.abs(qdd[0]! - want) / Math.max(1, Math.abs(want)));
    }
    // Measured: 1.69e-6 of the acceleration (the reference's nested central differences and the plant's own
    // along the motion).
    expect(worst).toBeLessThan(2e-6);
  });

  it('refuses what it cannot run, naming it', async () => {
    const model = followerChain();
    expect(() => new ReducedSimulation(model, { ground: {} })).toThrow(/ground/);
    await expect(createModelPlant(model, { ground: {} })).rejects.toThrow(
      /link_joint.*simulated in its own coordinates instead, the ground and its contact boxes need the Rapier construction/,
    );
    expect(() => new ReducedSimulation(model, { hold: ['f'] })).toThrow(
      /f is held but follows CoordinateCouplerConstraint couple_f: hold a instead/,
    );
    expect(() => new ReducedSimulation(model, { initialPose: { nope: 1 } })).toThrow(
      /initial pose: unknown coordinate nope/,
    );
  });
});
