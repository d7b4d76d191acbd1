// HuntCrossleyForce's contact forces against OpenSim 4.6's (tests/fixtures/opensim/contact.json, written by
// scripts/reference/contact.py): at each state the bodies' poses and velocities OpenSim had, and the force and
// torque about each body's origin that each HuntCrossleyForce reports there (getRecordValues). The bouncing ball
// (a sphere on a floor) above and in the floor, approaching, at rest and separating (its normal force then <= 0),
// sliding below and above the transition velocity and spinning; the dynamic walker's six spheres on its tilted
// platform at random states; three balls of two materials on one another and a tilted floor, in one set.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { ContactForces, contactSets } from '../../../src/model/force/huntCrossley.ts';
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import type { AnyModel } from '../../../src/model/schema.ts';
import { bodyStatesInto, type RecordedState } from '../../helpers/opensimStates.ts';
import { wrenchError } from '../../helpers/wrenchError.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../../fixtures/opensim/contact.json'), 'utf8')) as {
  forces: { ball: RecordedState[]; walker: RecordedState[]; spheres: RecordedState[] };
};
const read = (file: string) =>
  parseOsim(readFileSync(here(`../../fixtures/opensim/contact/${file}`), 'utf8'), file);

/** The worst force and torque error over the states, relative to the largest force (torque) of each record. */
function compare(model: AnyModel, rows: RecordedState[]): { worst: number; acting: number; silent: number } {
  const names = model.bodies.map((b) => b.name);
  const index = new Map(names.map((n, i) => [n, i]));
  const contact = new ContactForces(contactSets(model, (b) => index.get(b)));
  const poses = new Float64Array(POSE_STRIDE * names.length);
  const velocities = new Float64Array(VELOCITY_STRIDE * names.length);
  let worst = 0;
  let acting = 0;
  let silent = 0;
  for (const row of rows) {
    bodyStatesInto(names, row.bodies, poses, velocities);
    for (const set of contact.sets) {
      const one = new ContactForces([set]);
      const w = new Float64Array(WRENCH_STRIDE * names.length);
      one.add(poses, velocities, w);
      const want = row.forces[set.name]!;
      const bodies = [...new Set(set.surfaces.map((s) => (s.body < 0 ? 'ground' : names[s.body]!)))];
      for (const body of bodies) {
        const i = index.get(body);
        const f = ['X', 'Y', 'Z'].map((a) => want[`${set.name}.${body}.force.${a}`]!);
        const t = ['X', 'Y', 'Z'].map((a) => want[`${set.name}.${body}.torque.${a}`]!);
        if (f.every((x) => x === 0)) silent++;
        else acting++;
        if (i === undefined) continue;
        worst = Math.max(worst, wrenchError(w, i, f, t));
      }
    }
  }
  return { worst, acting, silent };
}

describe('HuntCrossleyForce', () => {
  it("gives the bouncing ball's contact force OpenSim 4.6 gives", () => {
    const { worst, acting, silent } = compare(read('BouncingBall_HuntCrossley.osim'), fixture.forces.ball);
    expect(acting).toBeGreaterThan(100);
    expect(silent).toBeGreaterThan(50);
    // Measured 1.8e-15 of the largest component (the stiffness's 2/3 power by libm's exp and log).
    expect(worst).toBeLessThan(5e-15);
  });

  it("gives the dynamic walker's contact forces OpenSim 4.6 gives", () => {
    const { worst, acting, silent } = compare(
      read('dynamic_walker_example_model.osim'),
      fixture.forces.walker,
    );
    expect(acting).toBeGreaterThan(40);
    expect(silent).toBeGreaterThan(50);
    // Measured 8.8e-15 of the largest component.
    expect(worst).toBeLessThan(2e-14);
  });

  it('gives three spheres on one another and a tilted floor, of two materials, the forces OpenSim 4.6 gives', () => {
    const { worst, acting } = compare(read('contact_spheres.osim'), fixture.forces.spheres);
    expect(acting).toBeGreaterThan(200);
    // Measured 2.4e-13 of the largest component. The sweep's order and Simbody's stop at a contact pulling apart
    // both matter here: the surfaces in the file's order, or every contact applied, fail this.
    expect(worst).toBeLessThan(5e-13);
  });
});
