// `run --activations FILE|JSON --duration S --preset seed|opensim --pelvis fixed|free --sample-dt S
//  [--lock-lumbar true|false]`: the ragdoll under constant excitations by muscle name (others 0), every
// coordinate by its OpenSim name in radians (pelvis translations in metres), sampled every sample-dt.

import { PRESETS } from '../../model/preset.ts';
import type { Model } from '../../model/schema.ts';
import { Simulation } from '../../sim/simulation.ts';
import { CliError, choice, loadModel, parseFlags, positiveNumber, readJsonArg } from './io.ts';

export interface RunResult {
  columns: string[];
  rows: number[][];
  steps: number;
  wall_s: number;
  real_time_factor: number;
}

export async function run(argv: readonly string[]): Promise<RunResult> {
  const flags = parseFlags(argv, {
    activations: { default: '{}' },
    duration: { default: '2' },
    preset: { default: 'seed' },
    pelvis: { default: 'fixed' },
    'sample-dt': { default: '0.01' },
    'lock-lumbar': { default: 'false' },
  });
  const model = loadModel();
  const excitations = readExcitations(model, readJsonArg('activations', flags.activations));
  const duration = positiveNumber('duration', flags.duration);
  const sampleDt = positiveNumber('sample-dt', flags['sample-dt']);
  const sim = await Simulation.create(model, {
    preset: choice('preset', flags.preset, PRESETS),
    pelvis: choice('pelvis', flags.pelvis, ['fixed', 'free'] as const),
    lockLumbar: choice('lock-lumbar', flags['lock-lumbar'], ['true', 'false'] as const) === 'true',
    excitations,
  });
  try {
    return sampleRun(sim, duration, sampleDt, (n) => sim.step(n));
  } finally {
    sim.free();
  }
}

/**
 * Advances `sim` for `duration` s through `advance` (one step per call), sampling every coordinate at t = 0 and
 * every `sampleDt` s (a whole multiple of the physics step), and times the loop.
 */
export function sampleRun(
  sim: Simulation,
  duration: number,
  sampleDt: number,
  advance: (steps: number) => void,
): RunResult {
  const every = Math.round(sampleDt / sim.dt);
  if (every < 1 || Math.abs(every * sim.dt - sampleDt) > 1e-9 * sampleDt) {
    throw new CliError(
      `--sample-dt must be a whole multiple of the physics step ${sim.dt} s, got ${sampleDt}`,
    );
  }
  const steps = Math.round(duration / sim.dt);
  const rows: number[][] = [];
  const q = new Float64Array(sim.coordinateNames.length);
  const sample = () => rows.push([sim.time, ...sim.coordinates(q)]);
  const t0 = performance.now();
  sample();
  for (let s = 1; s <= steps; s++) {
    advance(1);
    if (s % every === 0) sample();
  }
  const wall = (performance.now() - t0) / 1000;
  return {
    columns: ['time', ...sim.coordinateNames],
    rows,
    steps,
    wall_s: wall,
    real_time_factor: (steps * sim.dt) / wall,
  };
}

/** {muscle name: excitation in [0, 1]}; unknown names and values outside [0, 1] are CliErrors. */
export function readExcitations(model: Model, input: unknown): Record<string, number> {
  if (input === null || typeof input !== 'object' || Array.isArray(input)) {
    throw new CliError('--activations must be a JSON object mapping muscle names to excitations in [0, 1]');
  }
  const known = new Set(model.muscles.map((m) => m.name));
  for (const [name, value] of Object.entries(input)) {
    if (!known.has(name)) throw new CliError(`--activations: unknown muscle '${name}'`);
    if (typeof value !== 'number' || !Number.isFinite(value) || value < 0 || value > 1) {
      throw new CliError(`--activations.${name} must be a number in [0, 1]`);
    }
  }
  return input as Record<string, number>;
}
