// `bench [--seconds S]`: the default simulation (seed preset, pelvis fixed, all 92 muscles at 0.3) after a
// 2 s settling run, timed over S simulated seconds (default 20). Prints steps per second, microseconds per
// step split into physics (Rapier, body I/O, joint torques) and muscles (paths, fibers, forces), and a last
// line rtf=<real-time factor>. A benchmark, not a test: wall-clock numbers depend on the machine's load.
import { loadavg } from 'node:os';
import { Simulation } from '../simulation.ts';
import { loadModel, parseFlags, positiveNumber } from './io.ts';

const SETTLE_S = 2;
const EXCITATION = 0.3;

export async function run(argv: readonly string[]): Promise<string> {
  const flags = parseFlags(argv, { seconds: { default: '20' } });
  const seconds = positiveNumber('seconds', flags.seconds);
  const model = loadModel();
  const excitations = Object.fromEntries(model.muscles.map((m) => [m.name, EXCITATION]));
  const sim = await Simulation.create(model, { preset: 'seed', pelvis: 'fixed', excitations });
  try {
    sim.step(Math.round(SETTLE_S / sim.dt));
    sim.resetTimings();
    const steps = Math.round(seconds / sim.dt);
    const cpu0 = process.cpuUsage();
    const t0 = performance.now();
    sim.step(steps);
    const wall = (performance.now() - t0) / 1000;
    const cpu = process.cpuUsage(cpu0);
    const perStep = (s: number) => (s / steps) * 1e6;
    const physics = perStep(sim.timings.physicsSeconds);
    const muscles = perStep(sim.timings.muscleSeconds);
    const lines = [
      `simulation: seed preset, pelvis fixed, ${model.muscles.length} muscles at ${EXCITATION}, dt ${sim.dt} s, ${steps} steps (${seconds} s simulated)`,
      `steps_per_s=${(steps / wall).toFixed(0)}`,
      `us_per_step=${perStep(wall).toFixed(1)} physics=${physics.toFixed(1)} muscles=${muscles.toFixed(1)} muscle_share=${((100 * muscles) / (physics + muscles)).toFixed(1)}%`,
      // Other processes slow a 2-core machine down: the load average and this process's CPU time tell how much.
      `cpu_s=${((cpu.user + cpu.system) / 1e6).toFixed(2)} wall_s=${wall.toFixed(2)} load_avg_1m=${loadavg()[0]!.toFixed(2)}`,
      `rtf=${(seconds / wall).toFixed(2)}`,
    ];
    return `${lines.join('\n')}\n`;
  } finally {
    sim.free();
  }
}
