// Diagnostic (prints, asserts nothing): the pose controller held at each pose of
// tests/fixtures/opensim/static_optimization.json (opensim preset, from the pose, HOLD_S s), its sum of squared
// activations against the fixture's three OpenSim values, and the static optimisation at the held state with
// one modelling term changed at a time, so the gap between the plain OpenSim value and the controller's splits
// into its terms:
// - rigid: OpenSim's plain assumptions on the ragdoll's statics (gravity torques and moment arms: is the ragdoll
//   the model?);
// - rigid + passive (rigid fiber): passive fiber force put back, the fiber where the rigid tendon puts it;
// - held fiber, no passive: the active force at the simulation's own fiber lengths (compliant tendon);
// - held fiber: the controller's force model (active and passive at the fiber lengths) with gravity torques only;
// - held fiber, sim torques: the same, meeting the torques the simulation's tendons actually exert (so the
//   controller's feedback and integral terms are in);
// - SQP, equilibrium force model: the optimum of sum a^2 with each muscle's real static force F(a) (tendon
//   force at its equilibrium fiber for that activation, nonlinear in a), by sequential QP from the simulation's
//   activations: if it equals the held-fiber value, the controller's linearised solution is the optimum.
// Run: npx tsx scripts/reference/so-gap.ts            (the simulation's section 4.1 rules, as the app)
//      RULES=opensim npx tsx scripts/reference/so-gap.ts   (OpenSim's Thelen2003Muscle, as the criterion test)
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import {
  createLinearForces,
  heldFiberForce,
  type LinearForces,
  rigidTendonForce,
} from '../../src/control/muscleForce.ts';
import { PoseController } from '../../src/control/poseController.ts';
import { StaticOptimizer } from '../../src/control/staticOptimization.ts';
import { parseModel } from '../../src/model/load.ts';
import { activeForceLength, passiveForceLength } from '../../src/model/muscle/curves.ts';
import { staticEquilibriumFiberLength } from '../../src/model/muscle/equilibrium.ts';
import { muscleParams } from '../../src/model/muscle/params.ts';
import { cosPennation, fiberLengthFromTendon } from '../../src/model/muscle/pennation.ts';
import { OPENSIM_RULES, SIMULATION_RULES } from '../../src/model/muscle/rules.ts';
import { computeMuscleState, createMuscleOutput, minimumFiberLength } from '../../src/model/muscle/thelen.ts';
import { Simulation } from '../../src/sim/simulation.ts';

interface Pose {
  label: string;
  coordinates: Record<string, number>;
  sum_squared_activations: number;
  with_passive_rigid_tendon: { sum_squared_activations: number };
  compliant_equilibrium: { sum_squared_activations: number };
}
const read = (path: string) => readFileSync(fileURLToPath(new URL(path, import.meta.url)), 'utf8');
const model = parseModel(JSON.parse(read('../../public/muscles.json')));
const fixture = JSON.parse(read('../../tests/fixtures/opensim/static_optimization.json')) as {
  settings: { free_coordinates: string[] };
  poses: Pose[];
};
const FREE = fixture.settings.free_coordinates;
const RULES = process.env.RULES === 'opensim' ? OPENSIM_RULES : SIMULATION_RULES;
const HOLD_S = Number(process.env.HOLD_S ?? 3);
const n = model.muscles.length;
const m = FREE.length;
const params = model.muscles.map((mu) => muscleParams(mu, 'opensim'));
const out = createMuscleOutput();
const print = (line: string) => process.stdout.write(`${line}\n`);

print(
  `rules: ${process.env.RULES === 'opensim' ? 'OpenSim (none of section 4.1)' : 'section 4.1 (the app)'}`,
);
for (const pose of fixture.poses) {
  const sim = await Simulation.create(model, {
    preset: 'opensim',
    initialPose: pose.coordinates,
    rules: RULES,
  });
  const controller = new PoseController(model, sim, { rules: RULES });
  controller.setTargets(Object.fromEntries(FREE.map((k) => [k, pose.coordinates[k]!])));
  controller.step(Math.round(HOLD_S / sim.dt));
  const st = controller.statics;
  st.update();
  const act = sim.activations();
  const fibers = sim.fiberLengths();
  const tensions = sim.forces();
  const L = st.mtuLengths;
  const simTorques = new Float64Array(m);
  for (let i = 0; i < n; i++)
    for (let j = 0; j < m; j++) simTorques[j]! += st.momentArms[i * m + j]! * tensions[i]!;

  /** Muscle i's tendon force at equilibrium with activation a at its held MTU length. */
  const equilibrium = (i: number, a: number) => {
    const p = params[i]!;
    const fiber = staticEquilibriumFiberLength(p, a, L[i]!, RULES);
    return computeMuscleState(p, a, fiber, L[i]!, out, RULES);
  };
  const solve = (
    fill: (f: LinearForces, opt: StaticOptimizer, i: number) => void,
    torques: ArrayLike<number>,
  ) => {
    const opt = new StaticOptimizer(n, m);
    const f = createLinearForces(n);
    for (let i = 0; i < n; i++) {
      opt.lower[i] = params[i]!.minimumActivation;
      fill(f, opt, i);
    }
    opt.momentArms.set(st.momentArms);
    opt.torques.set(torques);
    const a = Float64Array.from(act);
    return { opt, f, a, result: opt.solve(f, a) };
  };
  const rigid = (f: LinearForces, _: StaticOptimizer, i: number) => rigidTendonForce(params[i]!, L[i]!, f, i);
  const rigidPassive = (f: LinearForces, o: StaticOptimizer, i: number) => {
    rigid(f, o, i);
    const p = params[i]!;
    const fiber = fiberLengthFromTendon(p, L[i]!, p.tendonSlackLength);
    f.passive[i] =
      p.maxIsometricForce * passiveForceLength(p, fiber / p.optimalFiberLength) * cosPennation(p, fiber);
  };
  const heldActive = (f: LinearForces, _: StaticOptimizer, i: number) => {
    const p = params[i]!;
    const fiber = fibers[i]!;
    f.gain[i] =
      p.maxIsometricForce * activeForceLength(p, fiber / p.optimalFiberLength) * cosPennation(p, fiber);
  };
  const held = (f: LinearForces, o: StaticOptimizer, i: number) => {
    const p = params[i]!;
    heldFiberForce(p, fibers[i]!, L[i]!, 0, act[i]!, RULES, f, i);
    o.upper[i] = Math.max(o.lower[i]!, f.maxActivation[i]!);
  };
  /** Sequential QP on the equilibrium force model (total derivative dF/da by a forward difference). */
  const sqp = (torques: ArrayLike<number>) => {
    const run = solve(held, torques);
    for (let it = 0; it < 40; it++) {
      for (let i = 0; i < n; i++) {
        const a0 = Math.min(1 - 1e-6, Math.max(params[i]!.minimumActivation, run.a[i]!));
        const f0 = equilibrium(i, a0).tendonForce;
        const g = (equilibrium(i, a0 + 1e-6).tendonForce - f0) / 1e-6;
        run.f.gain[i] = g;
        run.f.passive[i] = f0 - g * a0;
        run.opt.upper[i] = 1;
      }
      run.result = run.opt.solve(run.f, run.a);
    }
    let residual = 0;
    for (let j = 0; j < m; j++) {
      let t = 0;
      for (let i = 0; i < n; i++) t += st.momentArms[i * m + j]! * equilibrium(i, run.a[i]!).tendonForce;
      residual = Math.max(residual, Math.abs(t - torques[j]!));
    }
    return { sumSquares: run.result.sumSquares, residual };
  };

  let simSum = 0;
  for (let i = 0; i < n; i++) simSum += act[i]! * act[i]!;
  const qError = Math.max(...FREE.map((k, j) => Math.abs(st.q[j]! - pose.coordinates[k]!)));
  const plain = pose.sum_squared_activations;
  const like = pose.compliant_equilibrium.sum_squared_activations;
  const rigidPassiveRef = pose.with_passive_rigid_tendon.sum_squared_activations;
  const row = (name: string, v: number, extra = '') =>
    print(`  ${name.padEnd(40)} ${v.toFixed(5)}  / plain ${(v / plain).toFixed(3)}${extra}`);
  print(
    `${pose.label}: held ${HOLD_S} s, largest |q - pose| ${((qError * 180) / Math.PI).toFixed(3)} deg, load ${loadavg()[0]!.toFixed(2)}`,
  );
  print(
    `  OpenSim: plain ${plain.toFixed(5)}, with passive (rigid tendon) ${rigidPassiveRef.toFixed(5)}, compliant equilibrium ${like.toFixed(5)}`,
  );
  row(
    'simulation activations',
    simSum,
    `  / compliant ${(simSum / like).toFixed(3)}  / rigid-passive ${(simSum / rigidPassiveRef).toFixed(3)}`,
  );
  row('SO rigid (OpenSim plain assumptions)', solve(rigid, st.holdTorques).result.sumSquares);
  row('SO rigid + passive (rigid fiber)', solve(rigidPassive, st.holdTorques).result.sumSquares);
  row('SO held fiber, no passive', solve(heldActive, st.holdTorques).result.sumSquares);
  row('SO held fiber (controller, gravity only)', solve(held, st.holdTorques).result.sumSquares);
  row('SO held fiber, simulation torques', solve(held, simTorques).result.sumSquares);
  const g = sqp(st.holdTorques);
  row('SQP equilibrium model, gravity only', g.sumSquares, `  residual ${g.residual.toExponential(1)} N m`);
  const s = sqp(simTorques);
  row(
    'SQP equilibrium model, simulation torques',
    s.sumSquares,
    `  residual ${s.residual.toExponential(1)} N m`,
  );
  const excess = FREE.flatMap((k, j) => {
    const d = simTorques[j]! - st.holdTorques[j]!;
    return Math.abs(d) > 0.05 ? [`${k} ${d.toFixed(2)}`] : [];
  });
  print(`  simulation muscle torque - gravity hold torque (N m, > 0.05): ${excess.join(', ') || '-'}`);
  const floor = model.muscles.flatMap((mu, i) => {
    const p = params[i]!;
    return fibers[i]! <= minimumFiberLength(p, RULES) * (1 + 1e-6)
      ? [`${mu.name} (a ${act[i]!.toFixed(3)})`]
      : [];
  });
  print(`  fibers at their minimum length: ${floor.join(', ') || '-'}`);
  sim.free();
}
