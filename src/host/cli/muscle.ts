// `muscle --states FILE|JSON --params seed|opensim [--rules simulation|opensim]`: the Thelen muscle's fiber
// velocity and forces at given states, with OpenSim's meanings (fiber forces along the fiber, tendon force
// along the tendon; SI units). Like OpenSim's Thelen2003Muscle, the muscle computes at its activation clamped
// to [minimum activation, 1] and its fiber no shorter than its minimum; a state beyond either is computed at
// the bound, and a warning on stderr says so.
// `muscle --model PATH.osim|PATH.json --states FILE|JSON`: the same outputs with the class and properties that
// model file gives each muscle (Thelen2003Muscle, Millard2012EquilibriumMuscle, DeGrooteFregly2016Muscle,
// Schutte1993Muscle_Deprecated), as OpenSim 4.6 computes them (no section 4.1 rule; MTU speed 0). De Groote's state is its normalized tendon
// force: the tendon beside the given fiber gives it (a slack tendon is computed at f_T = 0, its bound, and said).

import {
  clampActivation,
  computeMuscleState,
  createMuscleOutput,
  type MuscleParams,
  minimumFiberLength,
  muscleParams,
  OPENSIM_RULES,
  SIMULATION_RULES,
} from '../../model/muscle/index.ts';
import { createMuscleModel, createMuscleModelOutput, type MuscleModel } from '../../model/muscle/model.ts';
import { PRESETS, presetRules } from '../../model/preset.ts';
import { CliError, choice, loadModel, parseFlags, readJsonArg, readModelFile, type Warn } from './io.ts';
import { checkStates } from './limits.ts';

export interface MuscleStateInput {
  muscle: string;
  activation: number;
  fiber_length: number;
  mtu_length: number;
}

export interface MuscleStateOutput {
  fiber_velocity: number;
  tendon_force: number;
  active_fiber_force: number;
  passive_fiber_force: number;
  pennation_angle: number;
}

/**
 * `simulation`: the seed's section 4.1 rules on; `opensim`: plain Thelen2003Muscle. Without --rules, the rules
 * the Simulation runs with the same preset (presets.ts presetRules): seed -> simulation, opensim -> opensim.
 */
const RULES = { simulation: SIMULATION_RULES, opensim: OPENSIM_RULES } as const;

export async function run(argv: readonly string[], warn: Warn = () => {}): Promise<unknown> {
  const flags = parseFlags(argv, {
    states: { required: true },
    params: { default: '' },
    rules: { default: '' },
    model: { default: '' },
  });
  if (flags.model !== '') {
    if (flags.params !== '' || flags.rules !== '') {
      throw new CliError(
        `--${flags.params !== '' ? 'params' : 'rules'} is for the project's Thelen model; --model computes every muscle as its file gives it`,
      );
    }
    return runModelFile(flags.model, flags.states, warn);
  }
  if (flags.params === '') throw new CliError('missing required flag --params (or --model PATH.osim)');
  const preset = choice('params', flags.params, PRESETS);
  const rules =
    flags.rules === ''
      ? presetRules(preset)
      : RULES[choice('rules', flags.rules, ['simulation', 'opensim'] as const)];
  const model = loadModel();
  const params = new Map<string, MuscleParams>(model.muscles.map((m) => [m.name, muscleParams(m, preset)]));
  const out = createMuscleOutput();
  const states = readStates(readJsonArg('states', flags.states), params);
  const rulesName = rules === SIMULATION_RULES ? 'simulation' : 'opensim';
  states.forEach((s, i) => {
    const p = params.get(s.muscle)!;
    const a = clampActivation(p, s.activation);
    if (a !== s.activation) {
      warn(
        `--states[${i}].activation ${s.activation} is below ${s.muscle}'s minimum activation ${a}: computed at ${a}`,
      );
    }
    const lmin = minimumFiberLength(p, rules);
    if (s.fiber_length < lmin) {
      warn(
        `--states[${i}].fiber_length ${s.fiber_length} m is below ${s.muscle}'s minimum fiber length ${lmin} m (${rulesName} rules): computed at ${lmin} m`,
      );
    }
  });
  return states.map((s): MuscleStateOutput => {
    computeMuscleState(params.get(s.muscle)!, s.activation, s.fiber_length, s.mtu_length, out, rules);
    return {
      fiber_velocity: out.fiberVelocity,
      tendon_force: out.tendonForce,
      active_fiber_force: out.activeFiberForce,
      passive_fiber_force: out.passiveFiberForce,
      pennation_angle: out.pennationAngle,
    };
  });
}

/** `--model PATH`: every state computed by the muscle model of its muscle's class in that file. */
function runModelFile(path: string, statesFlag: string, warn: Warn): MuscleStateOutput[] {
  const file = readModelFile(path);
  const models = new Map<string, MuscleModel>();
  const muscle = (name: string): MuscleModel => {
    let m = models.get(name);
    if (!m) {
      const spec = file.muscles.find((x) => x.name === name)!;
      try {
        m = createMuscleModel(spec);
      } catch (e) {
        throw new CliError(`--model ${path}: ${e instanceof Error ? e.message : String(e)}`);
      }
      models.set(name, m);
    }
    return m;
  };
  const states = readStates(readJsonArg('states', statesFlag), new Set(file.muscles.map((m) => m.name)));
  const fibers = states.map((s, i) => {
    const m = muscle(s.muscle);
    const fiber = m.fiberStateOf(s.fiber_length, s.mtu_length);
    if (Number.isNaN(fiber)) {
      throw new CliError(
        `--states[${i}].fiber_length ${s.fiber_length} m is shorter than ${s.muscle}'s fixed fiber width (L_opt sin(pennation at optimal))`,
      );
    }
    return fiber;
  });
  const out = createMuscleModelOutput();
  return states.map((s, i): MuscleStateOutput => {
    const m = muscle(s.muscle);
    let fiber = fibers[i]!;
    if (m.fiberState === 'normalizedTendonForce' && fiber < 0) {
      warn(
        `--states[${i}]: ${s.muscle}'s tendon is slack at fiber_length ${s.fiber_length} m (normalized tendon force ${fiber}): computed at 0, its bound`,
      );
      fiber = 0;
    }
    m.evaluate(s.activation, fiber, s.mtu_length, 0, out);
    if (out.activation !== s.activation) {
      warn(
        `--states[${i}].activation ${s.activation} is outside ${s.muscle}'s activation range: computed at ${out.activation}`,
      );
    }
    if (m.fiberState === 'fiberLength' && out.fiberLength !== s.fiber_length) {
      warn(
        `--states[${i}].fiber_length ${s.fiber_length} m is below ${s.muscle}'s minimum fiber length ${out.fiberLength} m: computed at ${out.fiberLength} m`,
      );
    }
    return {
      fiber_velocity: out.fiberVelocity,
      tendon_force: out.tendonForce,
      active_fiber_force: out.activeFiberForce,
      passive_fiber_force: out.passiveFiberForce,
      pennation_angle: out.pennationAngle,
    };
  });
}

function readStates(input: unknown, muscles: { has(name: string): boolean }): MuscleStateInput[] {
  if (!Array.isArray(input)) {
    throw new CliError('--states must be a JSON array of {muscle, activation, fiber_length, mtu_length}');
  }
  checkStates(input.length);
  return input.map((s, i) => {
    const at = `--states[${i}]`;
    if (s === null || typeof s !== 'object' || Array.isArray(s))
      throw new CliError(`${at} must be an object`);
    const state = s as Record<string, unknown>;
    for (const key of Object.keys(state)) {
      if (!['muscle', 'activation', 'fiber_length', 'mtu_length'].includes(key)) {
        throw new CliError(`${at}: unknown field '${key}'`);
      }
    }
    if (typeof state.muscle !== 'string' || !muscles.has(state.muscle)) {
      throw new CliError(`${at}.muscle: unknown muscle ${JSON.stringify(state.muscle)}`);
    }
    const activation = state.activation;
    if (typeof activation !== 'number' || !(activation >= 0 && activation <= 1)) {
      throw new CliError(`${at}.activation must be a number in [0, 1]`);
    }
    for (const key of ['fiber_length', 'mtu_length'] as const) {
      const value = state[key];
      if (typeof value !== 'number' || !Number.isFinite(value) || value <= 0) {
        throw new CliError(`${at}.${key} must be a positive number of metres`);
      }
    }
    return state as unknown as MuscleStateInput;
  });
}
