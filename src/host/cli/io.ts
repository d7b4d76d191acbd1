// Command-line plumbing shared by the CLI commands: flags, JSON inputs, the model file, one-line errors.
import { existsSync, readFileSync } from 'node:fs';
import { basename, dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ModelError, parseAnyModel, parseModel } from '../../model/load.ts';
import { type ContactTriangleMesh, contactMeshesOf } from '../../model/mesh/contactMesh.ts';
import { MUSCLE_MODELS, type MuscleModelName, musclesFor } from '../../model/muscle/choice.ts';
import { parseOsim } from '../../model/osim/parse.ts';
import { MAX_STRIDE } from '../../model/ragdoll/standing.ts';
import type { AnyModel, AnyMuscle, Model } from '../../model/schema.ts';

/** Bad input from the user: the CLI prints its message on one line and exits with status 2. */
export class CliError extends Error {
  override name = 'CliError';
}

/**
 * Tells the user, on stderr, that an input was taken other than as given (clamped, rounded): one line each,
 * with what was asked and what was used. Commands warn only once every input has passed its checks, so a
 * refused command prints its one-line reason alone.
 */
export type Warn = (line: string) => void;

export type FlagSpec = Readonly<Record<string, { readonly required?: boolean; readonly default?: string }>>;

/** Parses `--name value` pairs; unknown flags, missing values and missing required flags are CliErrors. */
export function parseFlags<S extends FlagSpec>(argv: readonly string[], spec: S): Record<keyof S, string> {
  const out: Record<string, string> = {};
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i]!;
    if (!arg.startsWith('--')) throw new CliError(`unexpected argument '${arg}'`);
    const [key, inline] = arg.slice(2).split(/=(.*)/s, 2) as [string, string | undefined];
    if (!(key in spec)) throw new CliError(`unknown flag --${key} (expected ${flagList(spec)})`);
    const value = inline ?? argv[++i];
    if (value === undefined || (inline === undefined && value.startsWith('--'))) {
      throw new CliError(`flag --${key} needs a value`);
    }
    out[key] = value;
  }
  for (const [key, s] of Object.entries(spec)) {
    if (out[key] === undefined && s.default !== undefined) out[key] = s.default;
    if (out[key] === undefined && s.required) throw new CliError(`missing required flag --${key}`);
  }
  return out as Record<keyof S, string>;
}

function flagList(spec: FlagSpec): string {
  return Object.keys(spec)
    .map((k) => `--${k}`)
    .join(', ');
}

/** A flag whose value must be one of `choices`. */
export function choice<T extends string>(flag: string, value: string, choices: readonly T[]): T {
  if ((choices as readonly string[]).includes(value)) return value as T;
  throw new CliError(`--${flag} must be one of ${choices.join('|')}, got '${value}'`);
}

/** A decimal number as a user types one (Number() would also take '', ' ', '0x1f' and 'Infinity'). */
const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

/** A flag whose value must be a finite decimal number greater than zero. */
export function positiveNumber(flag: string, value: string): number {
  const n = DECIMAL.test(value) ? Number(value) : Number.NaN;
  if (!Number.isFinite(n) || n <= 0)
    throw new CliError(`--${flag} must be a finite positive number, got '${value}'`);
  return n;
}

/**
 * `--stride M`: how far the right foot starts ahead of the left standing (m, negative: the left ahead), a decimal
 * within MAX_STRIDE; only with the pelvis free (where the feet stand on the ground), else a CliError.
 */
export function strideFlag(value: string, pelvis: 'fixed' | 'free'): number {
  const n = DECIMAL.test(value) ? Number(value) : Number.NaN;
  if (!(Math.abs(n) <= MAX_STRIDE)) {
    throw new CliError(
      `--stride must be a number of metres in -${MAX_STRIDE}..${MAX_STRIDE}, got '${value}'`,
    );
  }
  if (n !== 0 && pelvis === 'fixed') {
    throw new CliError(
      '--stride: the pelvis is fixed (a stride is where the feet stand, with --pelvis free)',
    );
  }
  return n === 0 ? 0 : n;
}

/**
 * `seconds` as whole physics steps of `dt`: at least one (else a CliError), and a note when rounding changed
 * the time (null when it is a whole number of steps, to a relative 1e-9). `text` is the flag as typed.
 */
export function wholeSteps(
  flag: string,
  seconds: number,
  dt: number,
  text = String(seconds),
): { readonly steps: number; readonly note: string | null } {
  const steps = Math.round(seconds / dt);
  if (steps < 1) throw new CliError(`--${flag} ${text} s is shorter than one physics step (${dt} s)`);
  const ran = steps * dt;
  if (Math.abs(ran - seconds) <= 1e-9 * seconds) return { steps, note: null };
  const counted = steps === 1 ? '1 step' : `${steps} steps`;
  return {
    steps,
    note: `--${flag} ${text} s is not a whole number of ${dt} s physics steps: ran ${counted} (${Number(ran.toPrecision(12))} s)`,
  };
}

/** Reads a JSON value given inline (starting with `{` or `[`) or as a file path. */
export function readJsonArg(flag: string, value: string): unknown {
  const trimmed = value.trimStart();
  const inline = trimmed.startsWith('{') || trimmed.startsWith('[');
  let text: string;
  if (inline) {
    text = value;
  } else {
    try {
      text = readFileSync(value, 'utf8');
    } catch (e) {
      throw new CliError(`--${flag}: cannot read '${value}': ${(e as NodeJS.ErrnoException).code ?? e}`);
    }
  }
  try {
    return JSON.parse(text);
  } catch (e) {
    throw new CliError(`--${flag}: invalid JSON${inline ? '' : ` in '${value}'`}: ${(e as Error).message}`);
  }
}

const defaultModelPath = fileURLToPath(new URL('../../../public/muscles.json', import.meta.url));

/** Loads and validates the project's model (public/muscles.json). */
export function loadModel(path: string = defaultModelPath): Model {
  return parseModel(JSON.parse(readFileSync(path, 'utf8')));
}

const millardModelPath = fileURLToPath(new URL('../../../public/muscles-millard.json', import.meta.url));

/** gait2392 with OpenSim's own Millard2012EquilibriumMuscles (public/muscles-millard.json), validated. */
export function loadMillardModel(path: string = millardModelPath): AnyModel {
  return parseAnyModel(JSON.parse(readFileSync(path, 'utf8')));
}

/**
 * `--muscle-model thelen|millard|degroote`: the muscle model's name and the muscles the simulation runs with it
 * (model.muscles; public/muscles-millard.json's; model.muscles converted by replaceMuscles).
 */
export function muscleModelFlag(
  value: string,
  model: Model,
): { readonly name: MuscleModelName; readonly muscles: readonly AnyMuscle[] } {
  const name = choice('muscle-model', value, MUSCLE_MODELS);
  return { name, muscles: musclesFor(name, model, name === 'millard' ? loadMillardModel() : null) };
}

/**
 * The ContactMeshes' triangle meshes of a model read from `path` (contactMeshesOf): each file where OpenSim finds it,
 * relative to the model file's folder (ContactMesh::loadMesh), else in the Geometry folder beside it (as the
 * display meshes are); a missing or unreadable file as a one-line CliError.
 */
export function readContactMeshes(model: AnyModel, path: string): Map<string, ContactTriangleMesh> {
  const folder = dirname(path);
  const bytesOf = (file: string): Uint8Array | null => {
    for (const p of [resolve(folder, file), resolve(folder, 'Geometry', basename(file))]) {
      if (existsSync(p)) return new Uint8Array(readFileSync(p));
    }
    return null;
  };
  try {
    return contactMeshesOf(model, bytesOf, `is neither in ${folder} nor in its Geometry folder`);
  } catch (e) {
    throw new CliError(`--model ${path}: ${e instanceof Error ? e.message : String(e)}`);
  }
}

/** An .osim (OpenSim's XML, read as OpenSim 4.6 reads it) or a model JSON; bad files as one-line CliErrors. */
export function readModelFile(path: string): AnyModel {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    throw new CliError(`--model: cannot read '${path}': ${(e as NodeJS.ErrnoException).code ?? e}`);
  }
  try {
    if (path.toLowerCase().endsWith('.json')) return parseAnyModel(JSON.parse(text));
    return parseOsim(text, path);
  } catch (e) {
    const reason = e instanceof ModelError ? e.issues[0]! : e instanceof Error ? e.message : String(e);
    throw new CliError(`--model ${path}: ${reason.split('\n')[0]}`);
  }
}
