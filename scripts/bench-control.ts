// Times the pose controller's tick in Node: a 3 s reach (right knee to 60 deg flexion, left hip to 30 deg) per
// preset, ticking every DEFAULT_CONTROL_INTERVAL physics steps as the app and the CLI do, after a 1 s warm-up
// reach (V8 compiles the hot code in the first ~0.1 s of ticks, which then take tens of ms). Prints the
// tick's wall time (median, 95th and 99th percentiles, largest, and the run's first tick, whose optimisation
// starts cold), the part spent reading the ragdoll's statics, the optimiser's iterations, and the physics
// step for scale.
// Run: npx tsx scripts/bench-control.ts   (a benchmark, not a test: numbers depend on the machine's load)
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { PoseController } from '../src/control/poseController.ts';
import { parseModel } from '../src/model/load.ts';
import { PRESETS } from '../src/sim/presets.ts';
import { Simulation } from '../src/sim/simulation.ts';

const model = parseModel(
  JSON.parse(readFileSync(fileURLToPath(new URL('../public/muscles.json', import.meta.url)), 'utf8')),
);
const DEG = Math.PI / 180;
const SECONDS = 3;

function quantile(sorted: readonly number[], q: number): number {
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))]!;
}

async function warmUp(preset: (typeof PRESETS)[number]): Promise<void> {
  const sim = await Simulation.create(model, { preset, pelvis: 'fixed' });
  const controller = new PoseController(model, sim, { preset });
  controller.setTargets({ knee_angle_l: -45 * DEG, hip_flexion_r: 20 * DEG });
  controller.step(Math.round(1 / sim.dt));
  sim.free();
}

for (const preset of PRESETS) {
  await warmUp(preset);
  const sim = await Simulation.create(model, { preset, pelvis: 'fixed' });
  const controller = new PoseController(model, sim, { preset });
  controller.setTargets({ knee_angle_r: -60 * DEG, hip_flexion_l: 30 * DEG });
  const ticks: number[] = [];
  const statics: number[] = [];
  const steps: number[] = [];
  let iterations = 0;
  const total = Math.round(SECONDS / sim.dt);
  for (let s = 0; s < total; s++) {
    if (s % controller.interval === 0) {
      const t0 = performance.now();
      controller.tick();
      ticks.push(performance.now() - t0);
      iterations += controller.lastTick!.optimisation.iterations;
      // The statics alone, at the same state (the tick reads them first).
      const t1 = performance.now();
      controller.statics.update();
      statics.push(performance.now() - t1);
    }
    const t2 = performance.now();
    sim.step(1);
    steps.push(performance.now() - t2);
  }
  const first = ticks[0]!;
  const warm = ticks.slice(1).sort((a, b) => a - b);
  const staticsSorted = statics.slice(1).sort((a, b) => a - b);
  const stepSorted = steps.sort((a, b) => a - b);
  const ms = (x: number) => `${x.toFixed(3)} ms`;
  process.stdout.write(
    [
      `${preset}: ${ticks.length} ticks over ${SECONDS} s (every ${controller.interval} steps of ${sim.dt} s)`,
      `  tick: median ${ms(quantile(warm, 0.5))}, p95 ${ms(quantile(warm, 0.95))}, p99 ${ms(quantile(warm, 0.99))}, max ${ms(warm.at(-1)!)}, first (cold optimiser) ${ms(first)}`,
      `  of which statics (body state, gravity, inertias, moment arms): median ${ms(quantile(staticsSorted, 0.5))}`,
      `  optimiser: ${(iterations / ticks.length).toFixed(2)} active-set iterations per tick on average`,
      `  physics step for scale: median ${ms(quantile(stepSorted, 0.5))}`,
      '',
    ].join('\n'),
  );
  sim.free();
}
process.stdout.write(`load_avg_1m=${loadavg()[0]!.toFixed(2)}\n`);
