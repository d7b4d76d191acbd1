// `reach --target FILE|JSON --duration S --preset seed|opensim --pelvis fixed --sample-dt S`: the pose
// controller (src/control) takes the ragdoll to target joint angles {coordinate: rad} with its muscles alone;
// prints the same JSON as `run` (every coordinate by OpenSim name, sampled every sample-dt) plus the targets
// it held (the set ones and every other muscle-driven coordinate at its start) and the final excitations.
// The controller is built and checked for the fixed pelvis only (its statics have no ground contact), so
// `--pelvis free` is refused, as a link with a target and a free pelvis is in the app.
import { DEFAULT_CONTROL_INTERVAL, PoseController } from '../../control/poseController.ts';
import { PRESETS } from '../presets.ts';
import { Simulation } from '../simulation.ts';
import { CliError, choice, loadModel, parseFlags, positiveNumber, readJsonArg } from './io.ts';
import { type RunResult, sampleRun } from './run.ts';

export interface ReachResult extends RunResult {
  /** Every controlled coordinate's target, rad. */
  targets: Record<string, number>;
  /** Excitation per muscle after the last step. */
  final_excitations: Record<string, number>;
}

export async function run(argv: readonly string[]): Promise<ReachResult> {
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
    const controller = new PoseController(model, sim, { preset, interval: DEFAULT_CONTROL_INTERVAL });
    for (const name of Object.keys(targets)) {
      if (!controller.coordinates.includes(name)) {
        throw new CliError(
          `--target: '${name}' is not a muscle-driven coordinate (expected one of ${controller.coordinates.join(', ')})`,
        );
      }
    }
    controller.setTargets(targets);
    return {
      ...sampleRun(sim, duration, sampleDt, (n) => controller.step(n)),
      targets: controller.targets,
      final_excitations: Object.fromEntries(sim.muscleNames.map((name, i) => [name, sim.excitations[i]!])),
    };
  } finally {
    sim.free();
  }
}

/** {coordinate: finite number (rad)} ({} holds the start pose); anything else is a CliError. */
export function readTargets(input: unknown): Record<string, number> {
  if (input === null || typeof input !== 'object' || Array.isArray(input)) {
    throw new CliError('--target must be a JSON object mapping coordinate names to angles in radians');
  }
  for (const [name, value] of Object.entries(input)) {
    if (typeof value !== 'number' || !Number.isFinite(value)) {
      throw new CliError(`--target.${name} must be a finite number (radians)`);
    }
  }
  return input as Record<string, number>;
}
