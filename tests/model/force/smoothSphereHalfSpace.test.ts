// SmoothSphereHalfSpaceForce's contact forces against OpenSim 4.6's (tests/fixtures/opensim/smooth_contact.json,
// written by scripts/reference/smooth_contact.py): at each state the bodies' poses and velocities OpenSim had, and
// the force and torque about each body's origin that each force reports there (getRecordValues: the sphere's body,
// then the half-space's). opensim-core's bouncing ball (a 0.5 m sphere above, touching and in its floor,
// approaching and separating, sliding below and above the transition velocity, spinning) and Moco's 2D_gait
// (two spheres under each foot on a floor, the forces in the model's own components).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { addSmoothContactWrenches, smoothContacts } from '../../../src/model/force/smoothSphereHalfSpace.ts';
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import { type BodyAt, bodyStatesInto } from '../../helpers/opensimStates.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
interface StateRow {
  bodies: Record<string, BodyAt>;
  forces: Record<string, number[]>;
}
const fixture = JSON.parse(readFileSync(here('../../fixtures/opensim/smooth_contact.json'), 'utf8')) as {
  forces: { ball: StateRow[]; gait: StateRow[] };
};

/**
 * The worst force and torque error over the states: relative to the largest force (torque) of each record where the
 * normal force passes 1 N, absolute (N, N m) below. Away from the floor the force is the smoothing's tail,
 * 1/2 + 1/2 tanh(bd d) of a large negative bd d, whose doubles are the cancellation's in Simbody's expression as in
 * ours (1e-10 N forces differing in their fourth digit).
 */
function compare(file: string, rows: StateRow[]): { worst: number; tail: number; acting: number } {
  const model = parseOsim(readFileSync(here(`../../fixtures/opensim/contact/${file}`), 'utf8'), file);
  const names = model.bodies.map((b) => b.name);
  const index = new Map(names.map((n, i) => [n, i]));
  const contacts = smoothContacts(model.smoothContacts!, model.contactGeometry!, (b) => index.get(b));
  const poses = new Float64Array(POSE_STRIDE * names.length);
  const velocities = new Float64Array(VELOCITY_STRIDE * names.length);
  let worst = 0;
  let tail = 0;
  let acting = 0;
  for (const row of rows) {
    bodyStatesInto(names, row.bodies, poses, velocities);
    for (const c of contacts) {
      const w = new Float64Array(WRENCH_STRIDE * names.length);
      const f = addSmoothContactWrenches(c, poses, velocities, w);
      if (f > 1) acting++;
      const want = row.forces[c.name]!;
      [c.sphereBody, c.planeBody].forEach((body, side) => {
        if (body < 0) return;
        const force = want.slice(6 * side, 6 * side + 3);
        const torque = want.slice(6 * side + 3, 6 * side + 6);
        const fScale = f > 1 ? Math.max(...force.map(Math.abs)) : 1;
        const tScale = f > 1 ? Math.max(1e-300, ...torque.map(Math.abs)) : 1;
        for (let k = 0; k < 3; k++) {
          const at = WRENCH_STRIDE * body;
          const e = Math.max(
            Math.abs(w[at + k]! - force[k]!) / fScale,
            Math.abs(w[at + 3 + k]! - torque[k]!) / tScale,
          );
          if (f > 1) worst = Math.max(worst, e);
          else tail = Math.max(tail, e);
        }
      });
    }
  }
  return { worst, tail, acting };
}

describe('SmoothSphereHalfSpaceForce against OpenSim 4.6', () => {
  it("gives the bouncing ball's contact force as Simbody's SmoothSphereHalfSpaceForce", () => {
    const r = compare('BouncingBall_SmoothSphereHalfSpace.osim', fixture.forces.ball);
    // Measured: 3.0e-15 relative where it presses, 1.6e-15 N in the tails.
    expect(r.acting).toBeGreaterThan(40);
    expect(r.worst).toBeLessThan(1e-14);
    expect(r.tail).toBeLessThan(1e-14);
  });

  it("gives 2D_gait's four foot contacts as Simbody does", () => {
    const r = compare('2D_gait.osim', fixture.forces.gait);
    // Measured: 1.1e-13 relative where they press, 5.4e-13 N in the tails.
    expect(r.acting).toBeGreaterThan(100);
    expect(r.worst).toBeLessThan(3e-13);
    expect(r.tail).toBeLessThan(1e-12);
  });
});
