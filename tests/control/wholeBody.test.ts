// The whole-body balance QP: the problem it builds at a standing state solved to its KKT conditions (checked
// on the objective itself), the ground forces it plans carrying the body's weight,
// short standing runs under it, and the same doubles from two runs.
import { describe, expect, it } from 'vitest';
import { BoxQPSolver, boxQPObjective, expandFactored, FactoredBoxQPSolver } from '../../src/control/boxQP.ts';
import { PoseController } from '../../src/control/poseController.ts';
import { POSE_STRIDE } from '../../src/model/kinematics/layout.ts';
import { soleOf } from '../../src/model/ragdoll/colliders.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();

async function standing(seconds: number, preset: 'seed' | 'opensim' = 'seed') {
  const sim = await Simulation.create(model, { preset, pelvis: 'free' });
  const c = new PoseController(model, sim, { balance: 'qp' });
  const com = new Float64Array(6);
  const start = Float64Array.from(sim.centreOfMass(com));
  let farthest = 0;
  let lowest = 1;
  for (let i = 0; i < Math.round(seconds / sim.dt); i++) {
    c.step(1);
    sim.centreOfMass(com);
    farthest = Math.max(farthest, Math.hypot(com[0]! - start[0]!, com[2]! - start[2]!));
    lowest = Math.min(lowest, com[1]! / start[1]!);
  }
  return { sim, c, farthest, lowest };
}

describe('WholeBodyQP', () => {
  it('builds a problem whose solution meets the KKT conditions, the ground forces carrying the weight', async () => {
    const { sim, c } = await standing(0.3);
    try {
      const wb = c.wholeBody!;
      const p = expandFactored(wb.problem);
      const { n, m } = p;
      // 92 activations and 4 corners x 4 pyramid edges on each foot; 6 rows a foot, COM 2, pelvis 3, trunk 3, 13
      // coordinates.
      expect(n).toBe(92 + 32);
      expect(m).toBe(12 + 2 + 3 + 3 + 13);
      expect(Array.from(p.upper.subarray(92, n)).every((u) => u === Number.POSITIVE_INFINITY)).toBe(true);
      // Solved as the controller solves it (A = H B) and stored whole.
      const factored = new FactoredBoxQPSolver(n, m, wb.problem.p);
      const stored = new BoxQPSolver(n, m);
      const zs = [new Float64Array(n), new Float64Array(n)];
      expect(factored.solve(wb.problem, zs[0]!, { maxIterations: 10000 }).converged).toBe(true);
      expect(stored.solve(p, zs[1]!, { maxIterations: 10000 }).converged).toBe(true);
      // The KKT conditions with the gradient and curvature taken from the objective itself, by central
      // differences along each unknown (exact for a quadratic but for rounding), not from the solver's
      // multipliers: with penalties up to 1e4 and curvatures up to 1e9 an explicit gradient rho (b - A z) loses
      // its digits. Measured as the Newton step g_i / H_ii each unknown is from its optimum with the others held:
      // zero where free, outward at a bound.
      const delta = 1e-3;
      const worst: number[] = [];
      for (const z of zs) {
        const f0 = boxQPObjective(p, z);
        const moved = Float64Array.from(z);
        let worstStep = 0;
        for (let i = 0; i < n; i++) {
          moved[i] = z[i]! + delta;
          const up = boxQPObjective(p, moved);
          moved[i] = z[i]! - delta;
          const down = boxQPObjective(p, moved);
          moved[i] = z[i]!;
          const g = (up - down) / (2 * delta);
          const h = (up - 2 * f0 + down) / (delta * delta);
          const step = g / h;
          const violation = z[i] === p.lower[i] ? -step : z[i] === p.upper[i] ? step : Math.abs(step);
          worstStep = Math.max(worstStep, violation);
        }
        worst.push(worstStep);
      }
      // Measured: 1.0e-5 factored, 4.3e-5 stored (an activation, or a pyramid edge's force in units of an eighth
      // of the weight).
      for (const w of worst) expect(w).toBeLessThan(5e-5);
      // The planned ground forces carry the body's weight (it stands nearly still).
      let fy = 0;
      for (let k = 0; k < 8; k++) fy += wb.cornerForces[3 * k + 1]!;
      const weight = sim.spec.totalMass * sim.gravity;
      expect(Math.abs(fy - weight)).toBeLessThan(0.1 * weight);
    } finally {
      sim.free();
    }
  });

  it("builds the ground forces' columns as M^-1 J_P^T (n + mu t) at each sole corner (the coordinates' rows)", async () => {
    const { sim, c } = await standing(0.3);
    try {
      const wb = c.wholeBody!;
      const p = expandFactored(wb.problem);
      const { m } = p;
      const dyn = wb.dynamics;
      const st = c.statics;
      const dof = dyn.dof;
      const weightShare = (sim.spec.totalMass * sim.gravity) / 8;
      const J = new Float64Array(3 * dof);
      const bias = new Float64Array(3);
      const point = new Float64Array(3);
      const force = new Float64Array(dof);
      const acc = new Float64Array(dof);
      const mu = wb.gains.friction;
      let worst = 0;
      let largest = 0;
      let column = 92;
      // Both feet support (right, then left), corners in the solver's order, edges +x, -x, +z, -z.
      for (const side of ['r', 'l'] as const) {
        const sole = soleOf(sim.spec, side);
        const k0 = POSE_STRIDE * sole.body;
        const R = st.rotations.subarray(9 * sole.body, 9 * sole.body + 9);
        for (let corner = 0; corner < 4; corner++) {
          const x = corner === 0 || corner === 3 ? sole.heel : sole.toe;
          const z = corner < 2 ? sole.z + sole.halfWidth : sole.z - sole.halfWidth;
          for (let a = 0; a < 3; a++) {
            point[a] = st.bodyPoses[k0 + a]! + R[3 * a]! * x + R[3 * a + 1]! * sole.y + R[3 * a + 2]! * z;
          }
          J.fill(0);
          dyn.pointJacobian(sole.body, point, 0, J, bias, 0);
          for (let e = 0; e < 4; e++) {
            const f = [e === 0 ? mu : e === 1 ? -mu : 0, 1, e === 2 ? mu : e === 3 ? -mu : 0];
            for (let k = 0; k < dof; k++)
              force[k] = weightShare * (J[k]! * f[0]! + J[dof + k]! * f[1]! + J[2 * dof + k]! * f[2]!);
            dyn.solve(force, 0, acc, 0);
            // Rows 20.. are the controlled coordinates' accelerations (12 feet, 2 COM, 3 pelvis, 3 trunk).
            for (let k = 0; k < st.coordinates.length; k++) {
              const want = acc[sim.coordinateNames.indexOf(st.coordinates[k]!)]!;
              worst = Math.max(worst, Math.abs(p.A[column * m + 20 + k]! - want));
              largest = Math.max(largest, Math.abs(want));
            }
            column++;
          }
        }
      }
      expect(largest).toBeGreaterThan(1);
      // Measured: 1.6e-12 of 1407 (the same terms summed in another order, M factored otherwise).
      expect(worst).toBeLessThan(1e-14 * largest);
    } finally {
      sim.free();
    }
  });

  it('stands 3 s in both presets: the COM within 2.5 cm of the start, less than 1.5% lower', async () => {
    for (const preset of ['seed', 'opensim'] as const) {
      const { sim, farthest, lowest } = await standing(3, preset);
      sim.free();
      // Measured: 1.2 and 1.7 cm farthest, 0.7% and 0.6% lower (seed, opensim).
      expect(farthest).toBeLessThan(0.025);
      expect(lowest).toBeGreaterThan(0.985);
    }
  });

  it('ticks every 4 steps (the stance every 2) and, on subtalar feet, lifts a foot on one leg within 1.5 s', async () => {
    const sim = await Simulation.create(model, { pelvis: 'free', subtalar: true });
    try {
      const c = new PoseController(model, sim, { balance: 'qp' });
      expect(c.interval).toBe(4);
      expect(new PoseController(model, sim, { balance: 'stance' }).interval).toBe(2);
      c.setTargets({ hip_flexion_r: Math.PI / 4, knee_angle_r: -Math.PI / 3 });
      const com = new Float64Array(6);
      const start = sim.centreOfMass(com)[1]!;
      let lift = Number.NaN;
      for (let i = 0; i < 750 && Number.isNaN(lift); i++) {
        c.step(1);
        if (c.stance!.support === 'left' && c.stance!.overSupport) lift = sim.time;
      }
      // Measured: 0.79 s (the COM integral on one support brings it over the foot; without it the COM stopped
      // about a centimetre short and the lift never came).
      expect(lift).toBeLessThan(1.5);
      expect(sim.centreOfMass(com)[1]!).toBeGreaterThan(0.98 * start);
    } finally {
      sim.free();
    }
  });

  it('on hinge feet shifts nothing for a one-leg target: both soles support, the right leg waits, and it says why at once', async () => {
    const sim = await Simulation.create(model, { pelvis: 'free' });
    try {
      const c = new PoseController(model, sim, { balance: 'qp' });
      c.setTargets({ hip_flexion_r: Math.PI / 4, knee_angle_r: -Math.PI / 3 });
      const com = new Float64Array(6);
      const start = Float64Array.from(sim.centreOfMass(com));
      let highestHip = 0;
      for (let i = 0; i < 1000; i++) {
        c.step(1);
        expect(c.stance!.overSupport).toBe(false);
        highestHip = Math.max(highestHip, sim.coordinate('hip_flexion_r'));
      }
      expect(c.stance!.support).toBe('left');
      expect(c.stance!.problem).toMatch(
        /feet cannot roll sideways \(subtalar joints held\), and the whole-body QP keeps the COM between them/,
      );
      // Measured (seed, 2 s): the right hip at most 2.3 deg, the COM 0.39 cm from its start (with the COM sent
      // over the left foot it leaned and fell at 7.5 s).
      expect(highestHip).toBeLessThan(0.045);
      sim.centreOfMass(com);
      expect(Math.hypot(com[0]! - start[0]!, com[2]! - start[2]!)).toBeLessThan(0.006);
    } finally {
      sim.free();
    }
  });

  it('squats by default (hips 45 deg, knees -60 deg) in both presets, the targets within 5 deg over 5-6 s', async () => {
    const squat = {
      hip_flexion_r: 0.7854,
      knee_angle_r: -1.0472,
      hip_flexion_l: 0.7854,
      knee_angle_l: -1.0472,
    };
    for (const preset of ['seed', 'opensim'] as const) {
      const sim = await Simulation.create(model, { preset, pelvis: 'free' });
      try {
        const c = new PoseController(model, sim);
        c.setTargets(squat);
        let worst = 0;
        for (let i = 0; i < 3000; i++) {
          c.step(1);
          if (i < 2500) continue;
          for (const [k, v] of Object.entries(squat))
            worst = Math.max(worst, Math.abs(sim.coordinate(k) - v));
        }
        // Measured 3.3 / 2.2 deg (seed / opensim); within 5 deg from about 4 s.
        expect(worst).toBeLessThan((4 * Math.PI) / 180);
      } finally {
        sim.free();
      }
    }
  });

  for (const preset of ['seed', 'opensim'] as const) {
    it(`survives 150 N x 0.1 s pelvis pushes each way by default (${preset}), the COM back within 2.2 cm 5 s later`, async () => {
      for (const force of [
        [150, 0, 0],
        [-150, 0, 0],
        [0, 0, -150],
        [0, 0, 150],
      ] as const) {
        const sim = await Simulation.create(model, { preset, pelvis: 'free' });
        try {
          const c = new PoseController(model, sim);
          c.setTargets({});
          const com = new Float64Array(6);
          const start = Float64Array.from(sim.centreOfMass(com));
          let lowest = 1;
          let farthest = 0;
          for (let i = 0; i < 2750; i++) {
            if (sim.steps === 250) sim.push('pelvis', [...force], 0.1);
            c.step(1);
            sim.centreOfMass(com);
            lowest = Math.min(lowest, com[1]! / start[1]!);
            farthest = Math.max(farthest, Math.hypot(com[0]! - start[0]!, com[2]! - start[2]!));
          }
          // Measured (seed / opensim, forward, backward, left, right): the COM 2.2-3.6 / 2.5-4.3 cm away at most,
          // 0.02-1.65 / 1.33-1.80 cm at 5 s after the push, never below 0.993 of its height.
          expect(farthest).toBeGreaterThan(0.02);
          expect(Math.hypot(com[0]! - start[0]!, com[2]! - start[2]!)).toBeLessThan(0.022);
          expect(lowest).toBeGreaterThan(0.99);
        } finally {
          sim.free();
        }
      }
    });
  }

  it('gives the same doubles in two runs', async () => {
    const a = await standing(0.4);
    const b = await standing(0.4);
    try {
      expect(a.sim.stateHash()).toBe(b.sim.stateHash());
      expect(Array.from(a.c.excitations)).toEqual(Array.from(b.c.excitations));
    } finally {
      a.sim.free();
      b.sim.free();
    }
  });
});
