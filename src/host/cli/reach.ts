// `reach --target FILE|JSON --duration S --preset seed|opensim --pelvis fixed --sample-dt S`: the pose
// controller (src/control) takes the ragdoll to target joint angles {coordinate: rad} with its muscles alone;
// prints the same JSON as `run` (every coordinate by OpenSim name, sampled every sample-dt) plus the targets
// it held (the set ones and every other muscle-driven coordinate at its start) and the final excitations.
// The controller is built and checked for the fixed pelvis only (its statics have no ground contact), so
// `--pelvis free` is refused, as a link with a target and a free pelvis is in the app. A target outside its
// coordinate's range is held at the range's end (the controller clamps), and a warning on stderr says so.
import { DEFAULT_CONTROL_INTERVAL, PoseController, TargetError } from '../../control/poseController.ts';
import { PRESETS } from '../../model/preset.ts';
import { poseCoordinates } from '../../model/ragdoll/poseCoordinates.ts';
import { Simulation } from '../../sim/simulation.ts';
import { CliError, choice, loadModel, parseFlags, positiveNumber, readJsonArg, type Warn } from './io.ts';
import { planRun, type RunResult, sampleRun } from './run.ts';

export interface ReachResult extends RunResult {
  /** Every controlled coordinate's target, rad. */
  targets: Record<string, number>;
  /** Excitation per muscle after the last step. */
  final_excitations: Record<string, number>;
}

export async function run(argv: readonly string[], warn: Warn = () => {}): Promise<ReachResult> {
  const flags = parseFlags(argv, {
    target: { required: true },
    duration: { default: '3' },
    preset: { default: 'seed' },
    pelvis: { default: 'fixed' },
    'sample-dt': { default: '0.01' },
  });
  const model = loadModel();
  const targets = readTargets(readJsonArg('target', flags.target));
  const duration = positiveNumber('duration', flags.duration);
  const sampleDt = positiveNumber('sample-dt', flags['sample-dt']);
  const preset = choice('preset', flags.preset, PRESETS);
  if (flags.pelvis !== 'fixed') {
    throw new CliError(
      `--pelvis must be fixed: the pose controller holds poses on the fixed pelvis, got '${flags.pelvis}'`,
    );
  }
  const sim = await Simulation.create(model, {
    preset,
    pelvis: 'fixed',
  });
  try {
    const plan = planRun(sim, duration, sampleDt, { duration: flags.duration, sampleDt: flags['sample-dt'] });
    const controller = new PoseController(model, sim, { interval: DEFAULT_CONTROL_INTERVAL });
    setTargets(controller, targets);
    for (const note of plan.notes) warn(note);
    const ranges = new Map(poseCoordinates(model, sim.spec).map((c) => [c.name, c.range]));
    const held = controller.targets;
    for (const [name, asked] of Object.entries(targets)) {
      const range = ranges.get(name);
      if (held[name] !== asked && range) warn(clampNote(name, asked as number, held[name]!, range));
    }
    return {
      ...sampleRun(sim, plan, (n) => controller.step(n)),
      targets: controller.targets,
      final_excitations: Object.fromEntries(sim.muscleNames.map((name, i) => [name, sim.excitations[i]!])),
    };
  } finally {
    sim.free();
  }
}

/**
 * A JSON object {coordinate: value} ({} holds the start pose), else a CliError. Its names and values are checked
 * where they are used, by the controller (setTargets below).
 */
export function readTargets(input: unknown): Record<string, unknown> {
  if (input === null || typeof input !== 'object' || Array.isArray(input)) {
    throw new CliError('--target must be a JSON object mapping coordinate names to angles in radians');
  }
  return input as Record<string, unknown>;
}

/** controller.setTargets, its refusals worded as the CLI's errors. */
function setTargets(controller: PoseController, targets: Record<string, unknown>): void {
  try {
    controller.setTargets(targets);
  } catch (e) {
    if (!(e instanceof TargetError)) throw e;
    if (e.reason === 'unknown') {
      throw new CliError(
        `--target: '${e.coordinate}' is not a muscle-driven coordinate (expected one of ${controller.coordinates.join(', ')})`,
      );
    }
    throw new CliError(`--target.${e.coordinate} must be a finite number (radians)`);
  }
}

/** "--target.knee_angle_r -5 rad (-286.5 deg) is outside its range ...; held at -2.0944 rad (-120 deg)". */
function clampNote(name: string, asked: number, held: number, range: readonly [number, number]): string {
  const [lo, hi] = range;
  return `--target.${name} ${asked} rad (${deg(asked)} deg) is outside its range ${rad(lo)}..${rad(hi)} rad (${deg(lo)}..${deg(hi)} deg); held at ${rad(held)} rad (${deg(held)} deg)`;
}

/** Radians to 4 decimals and degrees to 1, the message edge's precision (trailing zeros dropped). */
const rad = (q: number) => String(Number(q.toFixed(4)));
const deg = (q: number) => String(Number(((q * 180) / Math.PI).toFixed(1)));
