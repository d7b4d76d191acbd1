// bodyVelocities against central differences of the tree's poses: the synthetic model of every joint type and
// its couplers (tests/fixtures/opensim/geometry_synthetic.osim) at a pose, with speeds on every coordinate whose
// speed is its rate (Ball and Free rotations, whose speeds are angular velocities, are left at 0).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../../src/model/kinematics/forward.ts';
import { bodyVelocities } from '../../../src/model/kinematics/jacobian.ts';
import { applyCouplers, coordinateVector, kinematicTree } from '../../../src/model/kinematics/tree.ts';
import * as m3 from '../../../src/model/math/mat3.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';

const file = fileURLToPath(new URL('../../fixtures/opensim/geometry_synthetic.osim', import.meta.url));
const model = parseOsim(readFileSync(file, 'utf8'), file);
const SPUN = new Set(['q_rx', 'q_ry', 'q_rz', 'q_b1', 'q_b2', 'q_b3']);

describe('bodyVelocities', () => {
  it("gives every body's angular and origin velocity the poses' central differences give", () => {
    const tree = kinematicTree(model);
    const q = coordinateVector(
      tree,
      Object.fromEntries(tree.coordinates.map((c, i) => [c, 0.3 * Math.sin(1.7 * i + 0.4)])),
    );
    const u = Float64Array.from(tree.coordinates, (c, i) =>
      SPUN.has(c) || tree.dependent[i] === 1 ? 0 : 0.5 + 0.9 * Math.cos(2.3 * i),
    );
    const h = 1e-6;
    const at = (sign: number) => {
      const x = Float64Array.from(q, (v, i) => (tree.dependent[i] === 1 ? v : v + sign * h * u[i]!));
      applyCouplers(tree.couplers, x);
      return solveTree(tree, x).bodies;
    };
    const plus = at(1);
    const minus = at(-1);
    const got = bodyVelocities(tree, q, u);
    let worst = 0;
    for (let b = 1; b < tree.bodies.length; b++) {
      const p = plus[b]!.translation;
      const m = minus[b]!.translation;
      const v = got[b]!.linear;
      worst = Math.max(
        worst,
        Math.abs((p.x - m.x) / (2 * h) - v.x),
        Math.abs((p.y - m.y) / (2 * h) - v.y),
        Math.abs((p.z - m.z) / (2 * h) - v.z),
      );
      // R+ R-^T = I + [w] 2h: its skew part over 4h.
      const d = m3.multiply(plus[b]!.rotation, m3.transpose(minus[b]!.rotation));
      const w = got[b]!.angular;
      worst = Math.max(
        worst,
        Math.abs((d[7] - d[5]) / (4 * h) - w.x),
        Math.abs((d[2] - d[6]) / (4 * h) - w.y),
        Math.abs((d[3] - d[1]) / (4 * h) - w.z),
      );
    }
    expect(tree.bodies.length).toBeGreaterThan(8);
    // Measured 1.4e-10 (the differences' own error: h^2 times third derivatives, and rounding over h).
    expect(worst).toBeLessThan(5e-10);
  });
});
