// The ragdoll's equations of motion against Rapier itself: the free ragdoll thrown into the air (muscles
// off), known forces at its bodies for one step, and the generalized accelerations that step gives against
// M^-1 (tau - h); the mass matrix's symmetry, definiteness and diagonal (the statics' inertias about each axis);
// and a muscle's generalized force through the body Jacobians: zero on the pelvis's rows, its moment arms on
// the coordinates'.
import { describe, expect, it } from 'vitest';
import { PELVIS_DOFS, RagdollDynamics } from '../../src/control/ragdollDynamics.ts';
import { RagdollStatics } from '../../src/control/ragdollStatics.ts';
import { POSE_STRIDE, WRENCH_STRIDE } from '../../src/model/kinematics/layout.ts';
import { kinematicTree } from '../../src/model/kinematics/tree.ts';
import { poseCoordinates } from '../../src/model/ragdoll/poseCoordinates.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();

async function setup(
  options: { muscleForces?: boolean; subtalar?: boolean; initialPose?: Record<string, number> } = {},
) {
  const sim = await Simulation.create(model, { pelvis: 'free', ...options });
  const controlled = poseCoordinates(model, sim.spec).map((c) => c.name);
  const statics = new RagdollStatics(sim, controlled);
  const dynamics = new RagdollDynamics(sim, statics);
  const update = () => {
    statics.update();
    dynamics.update();
  };
  return { sim, statics, dynamics, controlled, update };
}

describe('RagdollDynamics', () => {
  it('has a symmetric positive definite mass matrix whose diagonal is the inertia beyond each axis', async () => {
    const { sim, statics, dynamics, controlled, update } = await setup({
      initialPose: { hip_flexion_r: 0.6, knee_angle_r: -0.9, lumbar_bending: 0.2, arm_flex_l: 0.4 },
    });
    try {
      sim.step(20);
      update();
      const n = dynamics.dof;
      expect(n).toBe(sim.coordinateNames.length);
      for (let i = 0; i < n; i++) {
        for (let j = 0; j < n; j++) expect(dynamics.M[i * n + j]).toBe(dynamics.M[j * n + i]);
      }
      expect(() => dynamics.factor()).not.toThrow();
      // The pelvis's linear block is the total mass.
      for (let i = 3; i < 6; i++) expect(dynamics.M[i * n + i]).toBeCloseTo(sim.spec.totalMass, 10);
      controlled.forEach((name, k) => {
        const d = sim.coordinateNames.indexOf(name);
        expect(Math.abs(dynamics.M[d * n + d]! - statics.inertias[k]!)).toBeLessThan(
          1e-12 * statics.inertias[k]!,
        );
      });
    } finally {
      sim.free();
    }
  });

  it.each([
    { feet: 'one-body feet', subtalar: false },
    { feet: 'subtalar feet', subtalar: true },
  ])(
    'factors M = L^T L without fill-in and solves M x = v, in place and four at a time too ($feet)',
    async ({ subtalar }) => {
      const { sim, dynamics, update } = await setup({
        subtalar,
        initialPose: { hip_flexion_r: 0.6, knee_angle_r: -0.9, arm_flex_l: 0.4 },
      });
      try {
        sim.step(20);
        update();
        dynamics.factor();
        const n = dynamics.dof;
        const L = dynamics.L;
        const up = dynamics.parentDof;
        // L lower triangular, non-zero only on each speed's chain up (the tree's sparsity: no fill-in).
        const onChain = (k: number, l: number) => {
          for (let c = k; c >= 0; c = up[c]!) if (c === l) return true;
          return false;
        };
        let scale = 0;
        for (let i = 0; i < n * n; i++) scale = Math.max(scale, Math.abs(dynamics.M[i]!));
        for (let i = 0; i < n; i++) {
          for (let j = 0; j < n; j++) {
            if (!onChain(i, j)) expect(L[i * n + j]).toBe(0);
            // (L^T L)_ij = sum_k L_ki L_kj.
            let s = 0;
            for (let k = 0; k < n; k++) s += L[k * n + i]! * L[k * n + j]!;
            expect(Math.abs(s - dynamics.M[i * n + j]!)).toBeLessThan(1e-13 * scale);
          }
        }
        const v = new Float64Array(n);
        const x = new Float64Array(n).fill(7);
        const inPlace = new Float64Array(n);
        for (const first of [0, 6, 10, n - 1]) {
          v.fill(0);
          for (let i = first; i < n; i++) v[i] = Math.cos(3 * i + 1);
          dynamics.solve(v, 0, x, 0);
          inPlace.set(v);
          dynamics.solve(inPlace, 0, inPlace, 0);
          expect(Array.from(inPlace)).toEqual(Array.from(x));
          // M x = v.
          for (let i = 0; i < n; i++) {
            let s = 0;
            for (let k = 0; k < n; k++) s += dynamics.M[i * n + k]! * x[k]!;
            expect(Math.abs(s - v[i]!)).toBeLessThan(1e-9);
          }
        }
        // Four (or fewer) at once: each the doubles of its own solve.
        for (const count of [4, 3, 1]) {
          const four = new Float64Array(4 * n);
          const one = new Float64Array(n);
          for (let r = 0; r < count; r++)
            for (let i = 0; i < n; i++) four[r * n + i] = i % (r + 2) === 0 ? 0 : Math.sin(i + 5 * r);
          const given = Float64Array.from(four);
          dynamics.solveFour(four, 0, count);
          for (let r = 0; r < count; r++) {
            dynamics.solve(given, r * n, one, 0);
            expect(Array.from(four.subarray(r * n, r * n + n))).toEqual(Array.from(one));
          }
        }
      } finally {
        sim.free();
      }
    },
  );

  // Subtalar feet: the 0.1 kg talus between two hinges, resolved by 16 PGS iterations a substep (4 left 66 rad/s^2),
  // in the Simulation's 2 substeps there.
  it.each([
    { feet: 'one-body feet', subtalar: false, tolerance: 0.02 },
    { feet: 'subtalar feet', subtalar: true, tolerance: 0.04 },
  ])(
    'predicts the accelerations one Rapier step gives the free ragdoll in the air under known forces ($feet)',
    async ({ subtalar, tolerance }) => {
      const { sim, dynamics, update } = await setup({
        muscleForces: false,
        subtalar,
        initialPose: {
          hip_flexion_r: 0.4,
          knee_angle_r: -0.7,
          knee_angle_l: -0.2,
          lumbar_extension: -0.15,
        },
      });
      try {
        // Thrown up and spun: every body lifted at 12 m/s^2 for 0.1 s, the torso and a shank pushed sideways.
        const g = sim.gravity;
        for (const b of sim.spec.bodies) sim.push(b.name, [0, b.mass.mass * (g + 12), 0], 0.1);
        sim.push('torso', [60, 0, 80], 0.1);
        sim.push('tibia_l', [0, 0, -40], 0.1);
        // The elbows off their 0 deg limits (a limit's reaction is a force the equations do not know).
        sim.push('forearm_r', [12, 0, 0], 0.1);
        sim.push('forearm_l', [10, 0, 3], 0.1);
        sim.step(75);
        const n = dynamics.dof;
        const before = new Float64Array(n);
        const predicted = new Float64Array(n);
        const tau = new Float64Array(n);
        const coms = new Float64Array(3 * sim.spec.bodies.length);
        let worst = 0;
        let scale = 0;
        let fastest = 0;
        for (let trial = 0; trial < 4; trial++) {
          update();
          fastest = Math.max(fastest, Math.hypot(dynamics.nu[0]!, dynamics.nu[1]!, dynamics.nu[2]!));
          before.set(dynamics.nu);
          // Known forces at four bodies' centres of mass, for one step: tau = sum J_b^T f + passive - h.
          const forces: [string, [number, number, number]][] = [
            ['torso', [150 * (trial - 1.5), 100, -150]],
            ['foot_r', [0, -60, 40 * trial]],
            ['forearm_l', [30, 0, -30]],
            ['femur_l', [-90, 60, 75]],
          ];
          tau.set(dynamics.passive);
          for (let k = 0; k < n; k++) tau[k] = tau[k]! - dynamics.h[k]!;
          for (const [body, f] of forces) {
            sim.push(body, f, sim.dt);
            const b = sim.bodyNames.indexOf(body);
            const J = dynamics.bodyJacobians;
            for (let k = 0; k < n; k++) {
              tau[k] =
                tau[k]! +
                J[6 * n * b + 3 * n + k]! * f[0] +
                J[6 * n * b + 4 * n + k]! * f[1] +
                J[6 * n * b + 5 * n + k]! * f[2];
            }
          }
          dynamics.factor();
          dynamics.solve(tau, 0, predicted, 0);
          sim.step(1);
          update();
          sim.centreOfMass(coms);
          for (let k = 0; k < n; k++) {
            const measured = (dynamics.nu[k]! - before[k]!) / sim.dt;
            worst = Math.max(worst, Math.abs(measured - predicted[k]!));
            scale = Math.max(scale, Math.abs(predicted[k]!));
          }
        }
        // Still in the air (no contact force in the step), and turning.
        expect(coms[1]).toBeGreaterThan(1.0);
        expect(fastest).toBeGreaterThan(0.5);
        expect(scale).toBeGreaterThan(50);
        // Measured: 3.3 rad/s^2 (an arm's rotation about its long axis, whose damper Rapier's step and the
        // equations treat a little differently) against 236; the rest within 1.5 rad/s^2. Subtalar feet: 21.9
        // against 570 in 2 substeps of 16 PGS iterations (8.9 in 3, ankle_angle_r).
        expect(worst).toBeLessThan(tolerance * scale);
      } finally {
        sim.free();
      }
    },
  );

  it("maps a muscle's tension onto zero pelvis rows and its moment arms, through the body Jacobians", async () => {
    const { sim, statics, dynamics, controlled, update } = await setup({
      initialPose: { hip_flexion_r: 0.5, knee_angle_r: -1.0, hip_adduction_l: 0.1, lumbar_rotation: 0.2 },
    });
    try {
      sim.step(10);
      update();
      const geometry = sim.muscleGeometry();
      const n = dynamics.dof;
      const nb = sim.spec.bodies.length;
      const tree = kinematicTree(model);
      const poses = sim.bodyTransforms();
      const tension = new Float64Array(sim.muscleNames.length);
      const wrenches = new Float64Array(WRENCH_STRIDE * nb);
      const generalized = new Float64Array(tree.coordinates.length);
      const m = controlled.length;
      let worstPelvis = 0;
      let worstArm = 0;
      for (let i = 0; i < sim.muscleNames.length; i++) {
        tension.fill(0);
        tension[i] = 1;
        wrenches.fill(0);
        generalized.fill(0);
        geometry.applyTensions(tension, poses, wrenches, generalized);
        const tau = new Float64Array(n);
        for (let b = 0; b < nb; b++) {
          const w = WRENCH_STRIDE * b;
          const f = [wrenches[w]!, wrenches[w + 1]!, wrenches[w + 2]!];
          // Torque about the centre of mass: about the origin less (com - origin) x f.
          const r = [0, 1, 2].map((a) => statics.coms[3 * b + a]! - poses[POSE_STRIDE * b + a]!);
          const t = [
            wrenches[w + 3]! - (r[1]! * f[2]! - r[2]! * f[1]!),
            wrenches[w + 4]! - (r[2]! * f[0]! - r[0]! * f[2]!),
            wrenches[w + 5]! - (r[0]! * f[1]! - r[1]! * f[0]!),
          ];
          const J = dynamics.bodyJacobians;
          for (let k = 0; k < n; k++) {
            for (let a = 0; a < 3; a++)
              tau[k] = tau[k]! + J[6 * n * b + a * n + k]! * t[a]! + J[6 * n * b + (3 + a) * n + k]! * f[a]!;
          }
        }
        tree.coordinates.forEach((c, ci) => {
          const k = sim.coordinateNames.indexOf(c);
          if (k >= 0) tau[k] = tau[k]! + generalized[ci]!;
        });
        for (let k = 0; k < PELVIS_DOFS; k++) worstPelvis = Math.max(worstPelvis, Math.abs(tau[k]!));
        controlled.forEach((c, k) => {
          const d = sim.coordinateNames.indexOf(c);
          worstArm = Math.max(worstArm, Math.abs(tau[d]! - statics.momentArms[i * m + k]!));
        });
      }
      // Measured: 1e-16 and 4e-16.
      expect(worstPelvis).toBeLessThan(1e-12);
      expect(worstArm).toBeLessThan(1e-12);
    } finally {
      sim.free();
    }
  });
});
