// BushingForce's forces against OpenSim 4.6's (tests/fixtures/opensim/forces.json, written by
// scripts/reference/forces.py): at each state the bodies' poses and velocities OpenSim had, and the force and
// torque about each body's origin, in ground, that the bushing reports there (getRecordValues: frame 1's body, then
// frame 2's). opensim-core's BushingForceModel_30000 (translation only), BushingForceOffsetModel_30000 (frames
// offset and turned, every stiffness and damping set, on the ground and a slider), bouncing_block_30000's hip
// bushing (rotational, one frame offset) and the generator's wrist bushing (two turned, offset frames on two moving
// bodies, a ball joint between them).
import { describe, expect, it } from 'vitest';
import { addBushingWrenches, bodyFixedXYZInto, bushingOnBodies } from '../../../src/model/force/bushing.ts';
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import * as m3 from '../../../src/model/math/mat3.ts';
import { readForcesFixture, readForcesModel } from '../../helpers/forcesFixture.ts';
import { bodyStatesInto } from '../../helpers/opensimStates.ts';
import { wrenchError } from '../../helpers/wrenchError.ts';

const fixture = readForcesFixture();

/** The worst force and torque error over the states, relative to the largest force (torque) of each body's record. */
function compare(file: string): { worst: number; states: number } {
  const model = readForcesModel(file);
  const names = model.bodies.map((b) => b.name);
  const index = (b: string) => (b === 'ground' ? -1 : names.indexOf(b));
  const poses = new Float64Array(POSE_STRIDE * names.length);
  const velocities = new Float64Array(VELOCITY_STRIDE * names.length);
  let worst = 0;
  const rows = fixture.states[file]!;
  for (const row of rows) {
    bodyStatesInto(names, row.bodies, poses, velocities);
    for (const f of model.bushings!) {
      const w = new Float64Array(WRENCH_STRIDE * names.length);
      addBushingWrenches(bushingOnBodies(f, index), poses, velocities, w);
      const want = Object.values(row.forces[f.name]!);
      [f.body1, f.body2].forEach((body, side) => {
        const i = index(body);
        if (i < 0) return;
        const force = want.slice(6 * side, 6 * side + 3);
        const torque = want.slice(6 * side + 3, 6 * side + 6);
        worst = Math.max(worst, wrenchError(w, i, force, torque));
      });
    }
  }
  return { worst, states: rows.length };
}

describe('BushingForce against OpenSim 4.6', () => {
  // Measured: 0, 1.6e-15, 1.2e-13 (a torque component of the hip bushing) and 2.1e-14.
  for (const [file, states, tolerance] of [
    ['BushingForceModel_30000.osim', 20, 1e-15],
    ['BushingForceOffsetModel_30000.osim', 20, 5e-15],
    ['bouncing_block_30000.osim', 30, 3e-13],
    ['forces_synthetic.osim', 60, 5e-14],
  ] as const) {
    it(`gives ${file}'s bushing force and torque as Simbody's LinearBushing`, () => {
      const r = compare(file);
      expect(r.states).toBe(states);
      expect(r.worst).toBeLessThan(tolerance);
    });
  }

  it("reads SimTK's body-fixed X-Y-Z angles back from a rotation, and splits them at the singularity", () => {
    const out = new Float64Array(3);
    for (const [a, b, c] of [
      [0.3, -0.4, 1.2],
      [-2.9, 1.4, 0.1],
      [1.0, -1.5, -3.0],
    ] as const) {
      bodyFixedXYZInto(Float64Array.from(m3.fromBodyFixedXYZ(a, b, c)), 0, out, 0);
      for (let k = 0; k < 3; k++) expect(Math.abs(out[k]! - [a, b, c][k]!)).toBeLessThan(1e-12);
    }
    // At b = 90 deg only a + c is defined: SimTK puts it all in the first angle.
    bodyFixedXYZInto(Float64Array.from(m3.fromBodyFixedXYZ(0.3, Math.PI / 2, 0.2)), 0, out, 0);
    expect(out[0]).toBeCloseTo(0.5, 12);
    expect(out[1]).toBeCloseTo(Math.PI / 2, 12);
    expect(out[2]).toBe(0);
  });
});
