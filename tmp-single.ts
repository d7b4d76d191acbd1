import { solverIterationsFor } from './src/control/balance.ts';
import { PoseController } from './src/control/poseController.ts';
import { Simulation } from './src/sim/simulation.ts';
import { loadRepoModel } from './tests/helpers/model.ts';
const model = loadRepoModel();
const DEG = Math.PI / 180;
const poses = { knee60: { knee_angle_r: -1.0472 }, kick: { hip_flexion_r: 0.7854, knee_angle_r: -0.1745 } };
for (const [name, targets] of Object.entries(poses)) for (const balance of ['qp', 'stance'] as const) for (const preset of ['seed', 'opensim'] as const) {
  const sim = await Simulation.create(model, { preset, pelvis: 'free', subtalar: true, solverIterations: solverIterationsFor(balance, true) });
  const pc = new PoseController(model, sim, { balance });
  pc.setTargets(targets);
  const com = new Float64Array(6);
  const start = sim.centreOfMass(com)[1]!;
  let worst = 0, lowest = 1, lift = NaN;
  for (let i = 0; i < 5000; i++) {
    pc.step(1);
    if (Number.isNaN(lift) && pc.stance!.support === 'left' && pc.stance!.overSupport) lift = sim.time;
    lowest = Math.min(lowest, sim.centreOfMass(com)[1]! / start);
    if (sim.time > 9) for (const [n, w] of Object.entries(targets)) worst = Math.max(worst, Math.abs(sim.coordinate(n) - w));
  }
  console.log(name, balance, preset, 'lift', lift, 'worst_last_1s', (worst / DEG).toFixed(2), 'lowest', lowest.toFixed(3), 'problem', pc.stance?.problem);
  sim.free();
}
