// `run --activations FILE|JSON --duration S --preset seed|opensim --pelvis fixed|free --sample-dt S
//  [--lock-lumbar true|false] [--muscle-model thelen|millard|degroote] [--feet hinge|subtalar] [--stride M]
//  [--format json|mot|sto|csv]`: the ragdoll (on subtalar feet with `--feet subtalar`; standing with the right
//  foot M metres ahead of the left with `--stride M`, pelvis free) under constant excitations by muscle name (others 0), every coordinate by its OpenSim name in radians (pelvis
// translations in metres), sampled every sample-dt; as JSON, or as an OpenSim coordinates file (.mot, degrees),
// states file (.sto) or CSV, written by src/model/motion/. Runs whose rows or steps would not fit (limits.ts)
// are refused before they start.
// `run --model PATH.osim [--pelvis fixed|free]`: that model simulated body for body (src/sim/modelSimulation.ts),
// its own locked coordinates held and, with --pelvis fixed, its root joint's; with --pelvis free a floating root
// on the ground (src/sim/modelGround.ts); every model coordinate a column (JSON only).

import { samplesCsv } from '../../model/motion/csv.ts';
import { motColumns, writeMot } from '../../model/motion/mot.ts';
import { fiberStateName, stateNames, writeSto } from '../../model/motion/sto.ts';
import { PRESETS } from '../../model/preset.ts';
import { type AnyModel, bodyActuatorClass } from '../../model/schema.ts';
import type { ModelGroundOptions } from '../../sim/modelGround.ts';
import { createModelPlant, type ModelPlant } from '../../sim/modelPlant.ts';
import { Simulation } from '../../sim/simulation.ts';
import { floats, ownContact } from '../modelMode.ts';
import { FEET } from '../protocol.ts';
import { Recorder } from '../recorder.ts';
import {
  CliError,
  choice,
  loadModel,
  muscleModelFlag,
  parseFlags,
  positiveNumber,
  readContactMeshes,
  readJsonArg,
  readModelFile,
  strideFlag,
  type Warn,
  wholeSteps,
} from './io.ts';
import { checkFileRows, checkRows, checkSteps } from './limits.ts';

export interface RunResult {
  columns: string[];
  rows: number[][];
  steps: number;
  wall_s: number;
  real_time_factor: number;
}

/** What `run --format` prints: JSON (RunResult), or the text of an OpenSim .mot or .sto, or CSV. */
export const RUN_FORMATS = ['json', 'mot', 'sto', 'csv'] as const;
export type RunFormat = (typeof RUN_FORMATS)[number];

export async function run(argv: readonly string[], warn: Warn = () => {}): Promise<RunResult | string> {
  const flags = parseFlags(argv, {
    activations: { default: '{}' },
    duration: { default: '2' },
    preset: { default: 'seed' },
    pelvis: { default: 'fixed' },
    'sample-dt': { default: '0.01' },
    'lock-lumbar': { default: 'false' },
    'muscle-model': { default: 'thelen' },
    feet: { default: 'hinge' },
    stride: { default: '0' },
    format: { default: 'json' },
    model: { default: '' },
  });
  const format = choice('format', flags.format, RUN_FORMATS);
  if (flags.model !== '') {
    if (format !== 'json') throw new CliError(`--format ${format}: run --model prints JSON only for now`);
    return runModel(argv, flags, warn);
  }
  const model = loadModel();
  const { name: muscleModel, muscles } = muscleModelFlag(flags['muscle-model'], model);
  const excitations = readExcitations(model, readJsonArg('activations', flags.activations));
  const duration = positiveNumber('duration', flags.duration);
  const sampleDt = positiveNumber('sample-dt', flags['sample-dt']);
  const feet = choice('feet', flags.feet, FEET);
  const pelvis = choice('pelvis', flags.pelvis, ['fixed', 'free'] as const);
  const sim = await Simulation.create(model, {
    subtalar: feet === 'subtalar',
    stride: strideFlag(flags.stride, pelvis),
    preset: choice('preset', flags.preset, PRESETS),
    pelvis,
    lockLumbar: choice('lock-lumbar', flags['lock-lumbar'], ['true', 'false'] as const) === 'true',
    excitations,
    muscles,
  });
  try {
    const text = { duration: flags.duration, sampleDt: flags['sample-dt'] };
    const plan = planRun(sim, duration, sampleDt, text);
    if (format === 'json') {
      for (const note of plan.notes) warn(note);
      return sampleRun(sim, plan, (n) => sim.step(n));
    }
    const fiberState = fiberStateName(muscleModel);
    const states = { coordinates: model.coordinates, muscles };
    const numbers = {
      mot: 1 + sim.coordinateNames.length,
      sto: 1 + stateNames(states, fiberState).length,
      csv: 1 + sim.coordinateNames.length + 3 * sim.muscleNames.length,
    }[format];
    checkFileRows(text.duration, text.sampleDt, plan.rows, numbers, format);
    for (const note of plan.notes) warn(note);
    const recorder = new Recorder(sim, plan.rows);
    sampleRun(sim, plan, (n) => sim.step(n), undefined, recorder);
    const samples = recorder.snapshot();
    if (format === 'mot')
      return writeMot('musclepose coordinates', samples, motColumns(samples.coordinates, model.coordinates));
    if (format === 'sto') return writeSto('musclepose states', states, samples, fiberState);
    return samplesCsv(samples);
  } finally {
    sim.free();
  }
}

/** `run --model PATH`: the model file's own body, joints and muscles (ModelSimulation, or ReducedSimulation: modelPlant.ts). */
async function runModel(
  argv: readonly string[],
  flags: Readonly<Record<string, string>>,
  warn: Warn,
): Promise<RunResult> {
  for (const flag of ['preset', 'lock-lumbar', 'muscle-model', 'feet', 'stride']) {
    if (argv.includes(`--${flag}`)) {
      throw new CliError(`--${flag} is for the project's gait2392 ragdoll; --model runs the file as it is`);
    }
  }
  const file = readModelFile(flags.model!);
  const contactMeshes = readContactMeshes(file, flags.model!);
  const excitations = readExcitations(file, readJsonArg('activations', flags.activations!));
  const duration = positiveNumber('duration', flags.duration!);
  const sampleDt = positiveNumber('sample-dt', flags['sample-dt']!);
  let hold: string[] = [];
  let ground: ModelGroundOptions | undefined;
  if (argv.includes('--pelvis')) {
    const pelvis = choice('pelvis', flags.pelvis!, ['fixed', 'free'] as const);
    if (pelvis === 'free') {
      // Free: the floating root on the ground, its bodies' contact boxes touching it at the start.
      if (!floats(file)) {
        throw new CliError(
          `--pelvis free: ${flags.model}'s root does not float (no root joint of six coordinates, or of a plane's three or five); it runs as the file says without --pelvis`,
        );
      }
      // A model with contact forces of its own stands on them (as it runs without --pelvis).
      if (!ownContact(file)) ground = {};
    } else {
      hold = rootCoordinates(file);
      if (hold.length === 0)
        throw new CliError(`--pelvis fixed: ${flags.model}'s root joints have no coordinate`);
    }
  }
  let sim: ModelPlant;
  try {
    sim = await createModelPlant(file, { hold, excitations, ground, contactMeshes });
  } catch (e) {
    throw new CliError(`--model ${flags.model}: ${e instanceof Error ? e.message : String(e)}`);
  }
  try {
    const plan = planRun(sim, duration, sampleDt, {
      duration: flags.duration!,
      sampleDt: flags['sample-dt']!,
    });
    for (const note of plan.notes) warn(note);
    return sampleRun(sim, plan, (n) => sim.step(n));
  } finally {
    sim.free();
  }
}

/** The coordinates of the joints that hang from ground (the root's: a pelvis, arm26's base weld has none). */
function rootCoordinates(model: AnyModel): string[] {
  const roots = new Set(model.joints.filter((j) => j.parent === 'ground').map((j) => j.name));
  return model.coordinates.filter((c) => roots.has(c.joint)).map((c) => c.name);
}

/** What planRun and sampleRun read of a simulation (the ragdoll's Simulation and ModelSimulation both). */
export type Sampled = Pick<Simulation, 'dt' | 'coordinateNames' | 'time' | 'coordinates'>;

/** How a sampled run goes: its steps, a row every `every` steps, and what the rounding changed (warnings). */
export interface RunPlan {
  readonly steps: number;
  readonly every: number;
  /** Samples: t = 0 and every `every` steps. */
  readonly rows: number;
  readonly notes: readonly string[];
}

/**
 * Checks `duration` and `sampleDt` against `sim`'s physics step and the limits: sampleDt a whole multiple of
 * the step, duration at least one step (rounded to whole steps, noted when that changes it), rows and steps
 * within limits.ts. CliErrors otherwise; nothing has run yet.
 */
export function planRun(
  sim: Sampled,
  duration: number,
  sampleDt: number,
  /** The flags as typed, for the reasons. */
  text: { readonly duration: string; readonly sampleDt: string } = {
    duration: String(duration),
    sampleDt: String(sampleDt),
  },
): RunPlan {
  const every = Math.round(sampleDt / sim.dt);
  if (every < 1 || Math.abs(every * sim.dt - sampleDt) > 1e-9 * sampleDt) {
    throw new CliError(
      `--sample-dt must be a whole multiple of the physics step ${sim.dt} s, got ${sampleDt}`,
    );
  }
  const { steps, note } = wholeSteps('duration', duration, sim.dt, text.duration);
  const rows = Math.floor(steps / every) + 1;
  checkRows(text.duration, text.sampleDt, rows, 1 + sim.coordinateNames.length);
  checkSteps(`--duration ${text.duration} s`, steps, sim.dt);
  return { steps, every, rows, notes: note === null ? [] : [note] };
}

/** More columns for sampleRun: their names and what they read at each sample. */
export interface ExtraColumns<S = Simulation> {
  readonly columns: readonly string[];
  read(sim: S): readonly number[];
}

/**
 * Advances `sim` by the plan's steps through `advance` (one step per call), sampling every coordinate (and the
 * extra columns) at t = 0 and every `plan.every` steps, also into `recorder` when given, and times the loop.
 */
export function sampleRun<S extends Sampled>(
  sim: S,
  plan: RunPlan,
  advance: (steps: number) => void,
  extra?: ExtraColumns<S>,
  recorder?: { sample(sim: S): void },
): RunResult {
  const { steps, every } = plan;
  const rows: number[][] = [];
  const q = new Float64Array(sim.coordinateNames.length);
  const sample = () => {
    rows.push([sim.time, ...sim.coordinates(q), ...(extra?.read(sim) ?? [])]);
    recorder?.sample(sim);
  };
  const t0 = performance.now();
  sample();
  for (let s = 1; s <= steps; s++) {
    advance(1);
    if (s % every === 0) sample();
  }
  const wall = (performance.now() - t0) / 1000;
  return {
    columns: ['time', ...sim.coordinateNames, ...(extra?.columns ?? [])],
    rows,
    steps,
    wall_s: wall,
    real_time_factor: (steps * sim.dt) / wall,
  };
}

/**
 * {muscle name: excitation in [0, 1], CoordinateActuator or body actuator name: control within its bounds}; unknown names and
 * values out of range are CliErrors.
 */
export function readExcitations(
  model: Pick<AnyModel, 'muscles' | 'actuators' | 'bodyActuators'>,
  input: unknown,
): Record<string, number> {
  if (input === null || typeof input !== 'object' || Array.isArray(input)) {
    throw new CliError('--activations must be a JSON object mapping muscle names to excitations in [0, 1]');
  }
  const known = new Set(model.muscles.map((m) => m.name));
  const actuators = new Map<string, { minControl?: number; maxControl?: number; className: string }>([
    ...(model.actuators ?? []).map((a) => [a.name, { ...a, className: 'CoordinateActuator' }] as const),
    ...(model.bodyActuators ?? []).map((a) => [a.name, { ...a, className: bodyActuatorClass(a) }] as const),
  ]);
  for (const [name, value] of Object.entries(input)) {
    const actuator = actuators.get(name);
    if (actuator !== undefined) {
      const lo = actuator.minControl ?? Number.NEGATIVE_INFINITY;
      const hi = actuator.maxControl ?? Number.POSITIVE_INFINITY;
      if (typeof value !== 'number' || !Number.isFinite(value) || value < lo || value > hi) {
        throw new CliError(
          `--activations.${name} must be a number in [${lo}, ${hi}] (the ${actuator.className}'s control bounds)`,
        );
      }
      continue;
    }
    if (!known.has(name)) {
      throw new CliError(
        `--activations: unknown muscle '${name}'${actuators.size > 0 ? ' (nor actuator)' : ''}`,
      );
    }
    if (typeof value !== 'number' || !Number.isFinite(value) || value < 0 || value > 1) {
      throw new CliError(`--activations.${name} must be a number in [0, 1]`);
    }
  }
  return input as Record<string, number>;
}
