// ElasticFoundationForce's spring forces against OpenSim 4.6's (tests/fixtures/opensim/elastic_foundation.json,
// written by scripts/reference/elastic_foundation.py): at each state the bodies' poses and velocities OpenSim had,
// and the force and torque about each body's origin the force reports there (getRecordValues). opensim-core's
// bouncing ball (sphere.obj, 720 faces, on a floor), the tug of war's block (blockRemesh192.obj on its floor) and
// the block on a ContactSphere, at random states in and out of contact, sliding below and above the transition
// velocity; and one face against the law worked by hand.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import {
  ElasticFoundationForces,
  type ElasticMesh,
  type ElasticSet,
  elasticSets,
} from '../../../src/model/force/elasticFoundation.ts';
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { type ContactTriangleMesh, contactMeshesOf } from '../../../src/model/mesh/contactMesh.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import type { AnyModel } from '../../../src/model/schema.ts';
import { bodyStatesInto, type RecordedState } from '../../helpers/opensimStates.ts';
import { wrenchError } from '../../helpers/wrenchError.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../../fixtures/opensim/elastic_foundation.json'), 'utf8')) as {
  forces: {
    ball: RecordedState[];
    block: RecordedState[];
    dome: RecordedState[];
    visualize: RecordedState[];
  };
};
const contact = (file: string) => here(`../../fixtures/opensim/contact/${file}`);
const read = (file: string) => parseOsim(readFileSync(contact(file), 'utf8'), file);
const meshes = (model: AnyModel) =>
  contactMeshesOf(model, (f) => new Uint8Array(readFileSync(contact(f))), 'is missing');

/** The worst force and torque error over the states, relative to the largest force (torque) of each record. */
function compare(model: AnyModel, rows: RecordedState[]): { worst: number; acting: number; silent: number } {
  const names = model.bodies.map((b) => b.name);
  const index = new Map(names.map((n, i) => [n, i]));
  const forces = new ElasticFoundationForces(elasticSets(model, meshes(model), (b) => index.get(b)));
  const poses = new Float64Array(POSE_STRIDE * names.length);
  const velocities = new Float64Array(VELOCITY_STRIDE * names.length);
  let worst = 0;
  let acting = 0;
  let silent = 0;
  for (const row of rows) {
    bodyStatesInto(names, row.bodies, poses, velocities);
    const w = new Float64Array(WRENCH_STRIDE * names.length);
    forces.add(poses, velocities, w);
    for (const set of forces.sets) {
      const want = row.forces[set.name]!;
      for (const body of names) {
        const f = ['X', 'Y', 'Z'].map((a) => want[`${set.name}.${body}.force.${a}`]!);
        const t = ['X', 'Y', 'Z'].map((a) => want[`${set.name}.${body}.torque.${a}`]!);
        if (f.every((x) => x === 0)) silent++;
        else acting++;
        worst = Math.max(worst, wrenchError(w, index.get(body)!, f, t));
      }
    }
  }
  return { worst, acting, silent };
}

describe('ElasticFoundationForce', () => {
  it("gives the bouncing ball's mesh on its floor the force OpenSim 4.6 gives", () => {
    const { worst, acting, silent } = compare(read('BouncingBallModelEF.osim'), fixture.forces.ball);
    expect(acting).toBeGreaterThan(50);
    expect(silent).toBeGreaterThan(15);
    // Measured 2.4e-13 of the largest component (a torque's, about the ball's origin, of 720 springs' sum).
    expect(worst).toBeLessThan(5e-13);
  });

  it("gives the tug of war's block mesh on its floor the force OpenSim 4.6 gives", () => {
    const { worst, acting } = compare(read('tug_of_war_block_EF.osim'), fixture.forces.block);
    expect(acting).toBeGreaterThan(70);
    // Measured 3.8e-14.
    expect(worst).toBeLessThan(1e-13);
  });

  it('gives the block mesh on a ContactSphere the force OpenSim 4.6 gives', () => {
    const { worst, acting } = compare(read('block_on_sphere_EF.osim'), fixture.forces.dome);
    expect(acting).toBeGreaterThan(70);
    // Measured 1.8e-13.
    expect(worst).toBeLessThan(4e-13);
  });

  it("gives opensim-core's two sphere meshes on each other (visualize_contacts) the force OpenSim 4.6 gives", () => {
    const { worst, acting, silent } = compare(read('visualize_contacts.osim'), fixture.forces.visualize);
    expect(acting).toBeGreaterThan(40);
    expect(silent).toBeGreaterThan(10);
    // Measured 1.8e-13 (the nearest points by Eberly's distance to each face, as Simbody's; both meshes' springs at
    // half their areas).
    expect(worst).toBeLessThan(4e-13);
  });

  it('gives one face its spring, damping and friction as worked by hand', () => {
    // The body at (0.3, 0.05, 0.1), unturned; the floor the half-space y < 0 (x > 0 of a frame turned -90 deg about
    // z). Face 0's centroid (0, -0.054, 0) is 4 mm deep; face 1's is above the floor; face 2's is face 0's 1 cm
    // along x (given no area unless asked).
    const centroids = Float64Array.of(0, -0.054, 0, 0, -0.04, 0, 0.01, -0.054, 0);
    const floor = {
      name: 'floor',
      kind: 'halfSpace' as const,
      body: -1,
      host: -1,
      frame: Float64Array.of(0, 1, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0),
      radius: Number.POSITIVE_INFINITY,
    };
    const poses = new Float64Array(POSE_STRIDE);
    const velocities = new Float64Array(VELOCITY_STRIDE);
    const wrench = (vy: number, face2: number) => {
      const mesh: ContactTriangleMesh = {
        positions: new Float64Array(0),
        triangles: new Uint32Array(0),
        centroids,
        areas: Float64Array.of(0.002, 0.002, face2),
        normals: new Float64Array(9),
        faceRadii: new Float64Array(3),
        centre: [0, 0, 0],
        radius: 1,
      };
      const one: ElasticMesh = {
        name: 'm',
        body: 0,
        host: 0,
        frame: Float64Array.of(1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0),
        mesh,
        stiffness: 1e7,
        dissipation: 0.3,
        staticFriction: 0.8,
        dynamicFriction: 0.5,
        viscousFriction: 0.1,
      };
      const set: ElasticSet = {
        name: 'ef',
        transitionVelocity: 0.1,
        pairs: [{ mesh: one, other: floor }],
        meshPairs: [],
      };
      const b = { p: [0.3, 0.05, 0.1], R: [1, 0, 0, 0, 1, 0, 0, 0, 1], v: [0.2, vy, 0], w: [0, 0, 0] };
      bodyStatesInto(['b'], { b }, poses, velocities);
      const w = new Float64Array(WRENCH_STRIDE);
      new ElasticFoundationForces([set]).add(poses, velocities, w);
      return w;
    };
    // Moving at (0.2, -0.5, 0): v = v_floor - v_body = (-0.2, 0.5, 0), v_n 0.5 along the normal (0, 1, 0), slip
    // 0.2 along -x. f = 1e7 * 0.002 * 0.004 * (1 + 0.3 * 0.5) = 92 N; friction 92 * (min(2, 1) * (0.5 + 2 * 0.3 /
    // (1 + 4)) + 0.1 * 0.2) = 58.88 N along -x, at the floor's point (0.3, 0, 0.1): torque (0, -0.05, 0) x F about
    // the body's origin.
    const w = wrench(-0.5, 0);
    const want = [-58.88, 92, 0, 0, 0, -0.05 * 58.88];
    for (let k = 0; k < 6; k++) expect(w[k]).toBeCloseTo(want[k]!, 12);
    // Moving out at 4 m/s: 1 + 0.3 * (-4) < 0, no push and no friction.
    expect([...wrench(4, 0)]).toEqual([0, 0, 0, 0, 0, 0]);
    // Face 2 too: its own 92 N and friction at (0.31, 0, 0.1), its torque about z 0.01 * 92 - 0.05 * 58.88.
    const both = wrench(-0.5, 0.002);
    expect(both[0]).toBeCloseTo(2 * -58.88, 12);
    expect(both[1]).toBeCloseTo(2 * 92, 12);
    expect(both[5]).toBeCloseTo(2 * -0.05 * 58.88 + 0.01 * 92, 12);
  });
});
