// `bench [--seconds S] [--warmup S] [--muscle-model thelen|millard|degroote] [--stand true|false]
// [--feet hinge|subtalar] [--balance stance|qp]`: the default simulation (seed preset, pelvis fixed, all 92 muscles at 0.3, Thelen
// muscles unless asked otherwise), or with `--stand true` the body standing on its feet under the pose controller
// (pelvis free, the controller's ticks timed in the loop; under the whole-body QP, `--balance stance` the quasi-static stance), on subtalar feet with `--feet subtalar`, after an untimed warm-up (default 20 simulated seconds), timed over S simulated seconds
// (default 20). Prints steps per second, microseconds per
// step split into physics (body I/O, joint torques and Rapier's step, also given alone), muscles (paths, fibers,
// forces) and, standing, the controller's ticks (per step), the real-time factors of the timed run's ten
// consecutive blocks (blocks_rtf=min/median/max), and a last line rtf=<real-time factor> of the whole timed run. A
// benchmark, not a test: wall-clock numbers depend on the machine's load.
import { loadavg } from 'node:os';
import { BALANCES, DEFAULT_BALANCE, solverIterationsFor } from '../../control/balance.ts';
import { PoseController } from '../../control/poseController.ts';
import { DEFAULT_DT, Simulation } from '../../sim/simulation.ts';
import { FEET } from '../protocol.ts';
import {
  CliError,
  choice,
  loadModel,
  muscleModelFlag,
  parseFlags,
  positiveNumber,
  type Warn,
  wholeSteps,
} from './io.ts';
import { checkSteps } from './limits.ts';

// Untimed: the body settles (under 2 s) and V8 finishes tiering Rapier's WASM and the step's JS up in the
// background. Measured idle: timed 20 s after only 2 s of warm-up read rtf 9.9-10.3 while 60 s read 11.2-11.4.
const WARMUP_S = 20;
const EXCITATION = 0.3;
/** The timed steps in this many blocks, each's real-time factor reported (blocks_rtf). */
const BLOCKS = 10;

export async function run(argv: readonly string[], warn: Warn = () => {}): Promise<string> {
  const flags = parseFlags(argv, {
    seconds: { default: '20' },
    warmup: { default: String(WARMUP_S) },
    'muscle-model': { default: 'thelen' },
    stand: { default: 'false' },
    feet: { default: 'hinge' },
    balance: {},
  });
  const stand = choice('stand', flags.stand, ['true', 'false'] as const) === 'true';
  const feet = choice('feet', flags.feet, FEET);
  const named = flags.balance as string | undefined;
  const balance = named === undefined ? DEFAULT_BALANCE : choice('balance', named, BALANCES);
  if (named !== undefined && !stand) throw new CliError('--balance: applies standing (--stand true)');
  const seconds = positiveNumber('seconds', flags.seconds);
  const warmup = positiveNumber('warmup', flags.warmup);
  // The Simulation's step, known before building one: refused flags cost no Rapier world.
  const timed = wholeSteps('seconds', seconds, DEFAULT_DT, flags.seconds);
  const warm = wholeSteps('warmup', warmup, DEFAULT_DT, flags.warmup);
  checkSteps(
    `--warmup ${flags.warmup} s + --seconds ${flags.seconds} s`,
    warm.steps + timed.steps,
    DEFAULT_DT,
  );
  for (const note of [warm.note, timed.note]) if (note !== null) warn(note);
  const model = loadModel();
  const muscleModel = muscleModelFlag(flags['muscle-model'], model);
  const excitations = Object.fromEntries(model.muscles.map((m) => [m.name, EXCITATION]));
  const sim = await Simulation.create(model, {
    preset: 'seed',
    pelvis: stand ? 'free' : 'fixed',
    excitations: stand ? {} : excitations,
    muscles: muscleModel.muscles,
    subtalar: feet === 'subtalar',
    solverIterations: stand ? solverIterationsFor(balance, feet === 'subtalar') : undefined,
    clock: () => performance.now(),
  });
  try {
    const controller = stand ? new PoseController(model, sim, { balance }) : null;
    controller?.setTargets({});
    const advance = (n: number) => (controller ? controller.step(n) : sim.step(n));
    advance(warm.steps);
    sim.resetTimings();
    // Timed, the controller's ticks: what controller.step does once it has started (every interval-th step).
    let controlMs = 0;
    const timedControl = (c: PoseController, n: number) => {
      for (let i = 0; i < n; i++) {
        if (sim.steps % c.interval === 0) {
          const a = performance.now();
          c.tick();
          controlMs += performance.now() - a;
        }
        sim.step(1);
      }
    };
    const steps = timed.steps;
    // What ran, which the rounding to whole steps may have moved from the flags (then warned about).
    const simulated = Number((steps * sim.dt).toPrecision(12));
    const warmed = Number((warm.steps * sim.dt).toPrecision(12));
    // Timed in BLOCKS consecutive blocks (one clock read between two), so a slow run tells whether all of it
    // was slow (the machine's speed) or a few blocks (something else ran then).
    const blockRtf: number[] = [];
    const cpu0 = process.cpuUsage();
    const t0 = performance.now();
    let last = t0;
    for (let b = 0; b < BLOCKS; b++) {
      const n = Math.floor((steps * (b + 1)) / BLOCKS) - Math.floor((steps * b) / BLOCKS);
      if (controller) timedControl(controller, n);
      else sim.step(n);
      const now = performance.now();
      if (n > 0) blockRtf.push((n * sim.dt) / ((now - last) / 1000));
      last = now;
    }
    const wall = (last - t0) / 1000;
    const cpu = process.cpuUsage(cpu0);
    const perStep = (s: number) => (s / steps) * 1e6;
    const physics = perStep(sim.timings.physicsSeconds);
    const muscles = perStep(sim.timings.muscleSeconds);
    const rapier = perStep(sim.timings.rapierSeconds);
    const control = controller ? ` control=${perStep(controlMs / 1000).toFixed(1)}` : '';
    const lines = [
      stand
        ? `simulation: seed preset, standing (pelvis free, ${feet} feet) under the pose controller (${balance === 'qp' ? 'the whole-body QP' : 'the stance'}, a tick every ${controller?.interval} steps), ${model.muscles.length} ${muscleModel.name} muscles, dt ${sim.dt} s, ${steps} steps (${simulated} s simulated) after ${warmed} s of warm-up; the controller's ticks are in us_per_step and control, not in physics or muscles`
        : `simulation: seed preset, pelvis fixed, ${feet} feet, ${model.muscles.length} ${muscleModel.name} muscles at ${EXCITATION}, dt ${sim.dt} s, ${steps} steps (${simulated} s simulated) after ${warmed} s of warm-up`,
      `steps_per_s=${(steps / wall).toFixed(0)}`,
      `us_per_step=${perStep(wall).toFixed(1)} physics=${physics.toFixed(1)} rapier=${rapier.toFixed(1)} muscles=${muscles.toFixed(1)}${control} muscle_share=${((100 * muscles) / (physics + muscles)).toFixed(1)}%`,
      `blocks_rtf=${blockFigures(blockRtf)} (${blockRtf.length} blocks of ${Number(((steps / BLOCKS) * sim.dt).toPrecision(6))} s: min/median/max)`,
      // Other processes slow a 2-core machine down: the load average and this process's CPU time tell how much.
      `cpu_s=${((cpu.user + cpu.system) / 1e6).toFixed(2)} wall_s=${wall.toFixed(2)} load_avg_1m=${loadavg()[0]!.toFixed(2)}`,
      `rtf=${(simulated / wall).toFixed(2)}`,
    ];
    return `${lines.join('\n')}\n`;
  } finally {
    sim.free();
  }
}

/** min/median/max of the blocks' real-time factors (2 decimals). */
function blockFigures(rtf: readonly number[]): string {
  if (rtf.length === 0) return 'none';
  const sorted = [...rtf].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  const median = sorted.length % 2 === 1 ? sorted[mid]! : (sorted[mid - 1]! + sorted[mid]!) / 2;
  return [sorted[0]!, median, sorted[sorted.length - 1]!].map((x) => x.toFixed(2)).join('/');
}
