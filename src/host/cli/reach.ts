// `reach --target FILE|JSON --duration S --preset seed|opensim --pelvis fixed|free --sample-dt S
// [--push FILE|JSON] [--muscle-model thelen|millard|degroote] [--balance stance|qp] [--feet hinge|subtalar]
// [--stride M]`: the pose controller (src/control) takes the ragdoll (on subtalar feet with `--feet subtalar`; the
// right foot M metres ahead of the left with `--stride M`, pelvis free) to target joint angles
// {coordinate: rad} with its muscles alone, on the fixed pelvis or standing on its feet (`--target '{}'`:
// stand); prints the same JSON as `run` (every coordinate by OpenSim name, sampled every sample-dt) plus the
// whole-body centre of mass (com_x, com_y, com_z, m), the targets it held (the set ones and every other
// muscle-driven coordinate at its start), the final excitations and the standing controller's notices (the
// messages the page shows, with their times). Pushes: [{"t": s, "duration": s, "body":
// "pelvis", "force": [fx, fy, fz]}], newtons in ground (x forward, y up, z to the body's right at t = 0). A
// target outside its coordinate's range is held at the range's end (the controller clamps), and a warning on
// stderr says so. `--balance` picks the free pelvis's balance (PoseControllerOptions.balance: the whole-body QP,
// the default, or the quasi-static stance).
import { BALANCES, DEFAULT_BALANCE, solverIterationsFor } from '../../control/balance.ts';
import { PoseController, TargetError } from '../../control/poseController.ts';
import { PRESETS } from '../../model/preset.ts';
import { poseCoordinates } from '../../model/ragdoll/poseCoordinates.ts';
import { Simulation } from '../../sim/simulation.ts';
import { FEET, MAX_PUSH_DURATION, MAX_PUSH_FORCE, MAX_PUSHES } from '../protocol.ts';
import {
  CliError,
  choice,
  loadModel,
  muscleModelFlag,
  parseFlags,
  positiveNumber,
  readJsonArg,
  strideFlag,
  type Warn,
} from './io.ts';
import { planRun, type RunResult, sampleRun } from './run.ts';

export interface ReachResult extends RunResult {
  /** Every controlled coordinate's target, rad. */
  targets: Record<string, number>;
  /** Excitation per muscle after the last step. */
  final_excitations: Record<string, number>;
  /**
   * The standing controller's messages as the page shows them (why a lifted leg waits, targets both feet cannot
   * reach), each from the simulated time it began; message null: cleared. Empty on the fixed pelvis.
   */
  notices: { t: number; message: string | null }[];
}

export async function run(argv: readonly string[], warn: Warn = () => {}): Promise<ReachResult> {
  const flags = parseFlags(argv, {
    target: { required: true },
    duration: { default: '3' },
    preset: { default: 'seed' },
    pelvis: { default: 'fixed' },
    'sample-dt': { default: '0.01' },
    push: { default: '[]' },
    'muscle-model': { default: 'thelen' },
    balance: {},
    feet: { default: 'hinge' },
    stride: { default: '0' },
  });
  const model = loadModel();
  const { muscles } = muscleModelFlag(flags['muscle-model'], model);
  const targets = readTargets(readJsonArg('target', flags.target));
  const duration = positiveNumber('duration', flags.duration);
  const sampleDt = positiveNumber('sample-dt', flags['sample-dt']);
  const preset = choice('preset', flags.preset, PRESETS);
  const pelvis = choice('pelvis', flags.pelvis, ['fixed', 'free'] as const);
  const pushes = readPushes(readJsonArg('push', flags.push), duration);
  const named = flags.balance as string | undefined;
  const balance = named === undefined ? DEFAULT_BALANCE : choice('balance', named, BALANCES);
  const feet = choice('feet', flags.feet, FEET);
  const stride = strideFlag(flags.stride, pelvis);
  if (named !== undefined && pelvis === 'fixed') {
    throw new CliError('--balance: the pelvis is fixed (balance applies with --pelvis free)');
  }
  if (pelvis === 'fixed' && pushes.some((p) => p.body === 'pelvis')) {
    throw new CliError('--push: the pelvis is fixed (push it with --pelvis free)');
  }
  const sim = await Simulation.create(model, {
    preset,
    pelvis,
    muscles,
    subtalar: feet === 'subtalar',
    stride,
    solverIterations: pelvis === 'free' ? solverIterationsFor(balance, feet === 'subtalar') : undefined,
  });
  try {
    const plan = planRun(sim, duration, sampleDt, { duration: flags.duration, sampleDt: flags['sample-dt'] });
    const controller = new PoseController(model, sim, { balance });
    setTargets(controller, targets);
    for (const note of plan.notes) warn(note);
    const ranges = new Map(poseCoordinates(model, sim.spec).map((c) => [c.name, c.range]));
    const held = controller.targets;
    for (const [name, asked] of Object.entries(targets)) {
      const range = ranges.get(name);
      if (held[name] !== asked && range) warn(clampNote(name, asked as number, held[name]!, range));
    }
    for (const p of pushes) {
      if (!sim.bodyNames.includes(p.body)) {
        throw new CliError(`--push: unknown body '${p.body}' (expected one of ${sim.bodyNames.join(', ')})`);
      }
    }
    const starts = pushes.map((p) => Math.round(p.t / sim.dt));
    const notices: ReachResult['notices'] = [];
    let said: string | null = null;
    const advance = (n: number) => {
      for (let i = 0; i < n; i++) {
        pushes.forEach((p, k) => {
          if (starts[k] === sim.steps) sim.push(p.body, p.force, p.duration);
        });
        controller.step(1);
        const problem = controller.stance?.problem ?? null;
        if (problem !== said) {
          notices.push({ t: sim.time, message: problem });
          said = problem;
        }
      }
    };
    const com = new Float64Array(6);
    const columns = {
      columns: ['com_x', 'com_y', 'com_z'],
      read: (s: Simulation) => Array.from(s.centreOfMass(com).subarray(0, 3)),
    };
    return {
      ...sampleRun(sim, plan, advance, columns),
      targets: controller.targets,
      final_excitations: Object.fromEntries(sim.muscleNames.map((name, i) => [name, sim.excitations[i]!])),
      notices,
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

export interface Push {
  readonly t: number;
  readonly duration: number;
  readonly body: string;
  readonly force: readonly [number, number, number];
}

/** The --push list, each field checked (the body's name against the ragdoll's later), else a CliError. */
export function readPushes(input: unknown, runDuration: number): Push[] {
  if (!Array.isArray(input)) {
    throw new CliError('--push must be a JSON array of {"t", "duration", "body", "force": [fx, fy, fz]}');
  }
  if (input.length > MAX_PUSHES)
    throw new CliError(`--push: ${input.length} pushes; the limit is ${MAX_PUSHES}`);
  return input.map((p, i) => {
    const at = `--push[${i}]`;
    if (p === null || typeof p !== 'object' || Array.isArray(p))
      throw new CliError(`${at} must be an object`);
    const { t, duration, body, force, ...rest } = p as Record<string, unknown>;
    const extra = Object.keys(rest);
    if (extra.length > 0)
      throw new CliError(`${at}: unknown field '${extra[0]}' (expected t, duration, body, force)`);
    if (typeof t !== 'number' || !Number.isFinite(t) || t < 0 || t > runDuration) {
      throw new CliError(
        `${at}.t must be a time in seconds within the run (0..${runDuration}), got ${JSON.stringify(t)}`,
      );
    }
    if (
      typeof duration !== 'number' ||
      !Number.isFinite(duration) ||
      duration <= 0 ||
      duration > MAX_PUSH_DURATION
    ) {
      throw new CliError(
        `${at}.duration must be a positive number of seconds up to ${MAX_PUSH_DURATION}, got ${JSON.stringify(duration)}`,
      );
    }
    if (typeof body !== 'string') throw new CliError(`${at}.body must be a body name, e.g. "pelvis"`);
    if (
      !Array.isArray(force) ||
      force.length !== 3 ||
      !force.every((f) => typeof f === 'number' && Number.isFinite(f) && Math.abs(f) <= MAX_PUSH_FORCE)
    ) {
      throw new CliError(
        `${at}.force must be [fx, fy, fz] in newtons, each finite and at most ${MAX_PUSH_FORCE} in size`,
      );
    }
    return { t, duration, body, force: [force[0], force[1], force[2]] as const };
  });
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
