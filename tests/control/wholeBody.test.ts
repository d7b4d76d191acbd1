// The whole-body balance QP: the problem it builds at a standing state solved to its KKT conditions (by the
// explicit gradient, not the solver's own multipliers), the ground forces it plans carrying the body's weight,
// short standing runs under it, and the same doubles from two runs.
import { describe, expect, it } from 'vitest';
import { BoxQPSolver } from '../../src/control/boxQP.ts';
import { PoseController } from '../../src/control/poseController.ts';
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
  it('builds a problem whose minimiser meets the KKT conditions, the ground forces carrying the weight', async () => {
    const { sim, c } = await standing(0.3);
    try {
      const wb = c.wholeBody!;
      const p = wb.problem;
      const { n, m } = p;
      // 92 activations and 4 corners x 4 pyramid edges on each foot; 6 rows a foot, COM 2, pelvis 3, trunk 3, 13
      // coordinates.
      expect(n).toBe(92 + 32);
      expect(m).toBe(12 + 2 + 3 + 3 + 13);
      expect(Array.from(p.upper.subarray(92, n)).every((u) => u === Number.POSITIVE_INFINITY)).toBe(true);
      const solver = new BoxQPSolver(n, m);
      solver.refinement = 3;
      const z = new Float64Array(n);
      const result = solver.solve(p, z, { maxIterations: 10000 });
      expect(result.converged).toBe(true);
      // Gradient w z - A^T y with y = rho (b - A z): zero where free, outward at a bound, relative to its terms.
      const y = new Float64Array(m);
      for (let j = 0; j < m; j++) {
        let r = p.b[j]!;
        for (let i = 0; i < n; i++) r -= p.A[i * m + j]! * z[i]!;
        y[j] = p.rho[j]! * r;
      }
      let worst = 0;
      for (let i = 0; i < n; i++) {
        let g = p.weights[i]! * z[i]!;
        let size = Math.abs(g);
        for (let j = 0; j < m; j++) {
          g -= p.A[i * m + j]! * y[j]!;
          size += Math.abs(p.A[i * m + j]! * y[j]!);
        }
        const violation = z[i] === p.lower[i] ? -g : z[i] === p.upper[i] ? g : Math.abs(g);
        worst = Math.max(worst, violation / size);
      }
      // Measured: 1.6e-2 of the gradient's terms. The rows are dependent (33 task rows on 30 accelerations) with
      // penalties over eight decades, so the m x m system's condition number is ~1e13 and its refined solve is
      // that accurate, not more.
      expect(worst).toBeLessThan(0.025);
      // The planned ground forces carry the body's weight (it stands nearly still).
      let fy = 0;
      for (let k = 0; k < 8; k++) fy += wb.cornerForces[3 * k + 1]!;
      const weight = sim.spec.totalMass * sim.gravity;
      expect(Math.abs(fy - weight)).toBeLessThan(0.1 * weight);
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
