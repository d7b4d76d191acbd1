// The pose URL: everything that decides the motion lives in the hash, so the same link replays the same motion
// from t = 0 (and how it is shown: `cam`, `view`, `colour`). `#a=sar_r:0.8,grac_r:0.6&pelvis=fixed&preset=seed` plus
// optional keys (see KEYS: `muscle=millard`, `feet=subtalar`, `stride=0.35`, `dynamics=off`, `colour=cb`, ...); pose control
// is `target=knee_angle_r:-1.05,...` (rad; `target=` alone: on, every coordinate held where it starts). Decoding never
// throws: whatever is wrong is dropped or clamped and named in `warnings` (plain text, shown via textContent).

import {
  BALANCES,
  type Balance,
  DEFAULT_BALANCE,
  FEET,
  type Feet,
  MAX_PUSH_DURATION,
  MAX_PUSH_FORCE,
  MAX_PUSHES,
  MAX_STRIDE,
  MUSCLE_MODELS,
  type MuscleModelName,
  PELVIS_MODES,
  type PelvisMode,
  PRESETS,
  type Preset,
  type Push,
  type RunSpec,
  type SimConfig,
} from '../host/protocol.ts';
import type { PoseCoordinate } from '../model/ragdoll/poseCoordinates.ts';
import { SUBTALAR_BODIES } from '../model/ragdoll/spec.ts';
import { COLOUR_SCALES, type ColourScale } from './colour.ts';

/** Camera position and orbit target in ground (m). */
export interface CameraState {
  readonly position: readonly [number, number, number];
  readonly target: readonly [number, number, number];
}

export const BODY_VIEWS = ['bones', 'simple'] as const;
export type BodyView = (typeof BODY_VIEWS)[number];

export interface UrlState {
  /**
   * Muscle id -> excitation in (0, 1]; muscles not listed are at 0. gait2392's muscles, or with `model` that
   * model's (named as its file names them; the worker says which it lacks once it has read the file).
   */
  readonly excitations: Readonly<Record<string, number>>;
  readonly pelvis: PelvisMode;
  readonly preset: Preset;
  readonly activationDynamics: boolean;
  /** The muscles' model (`muscle=`; thelen, the default, is not written). */
  readonly muscleModel: MuscleModelName;
  /** The ragdoll's feet (`feet=subtalar`; hinge, the default, is not written). */
  readonly feet: Feet;
  /**
   * Standing (pelvis free), how far the right foot starts ahead of the left (`stride=0.35`, m; negative: the left
   * ahead; 0, the default, and any stride on the fixed pelvis are not written).
   */
  readonly stride: number;
  /**
   * Standing (pelvis free), the standing controller (`balance=qp`; the default, DEFAULT_BALANCE, and any balance on
   * the fixed pelvis are not written).
   */
  readonly balance: Balance;
  /** Run exactly this many physics steps from t = 0, then pause (null: run on). */
  readonly steps: number | null;
  readonly camera: CameraState | null;
  /** What the bodies are drawn as: the bone meshes, or the capsules (`view=simple`; bones, the default, is not written). */
  readonly view: BodyView;
  /**
   * Pose control targets (coordinate -> rad, OpenSim names and signs), or null when pose control is off: on
   * the bench (pelvis fixed) or standing (pelvis free).
   */
  readonly targets: Readonly<Record<string, number>> | null;
  /** Pushes from t = 0 (`push=step:body:fx:fy:fz:duration,...`, in step order), replayed by the link. */
  readonly pushes: readonly Push[];
  /** The muscles' colour scale (`colour=cb`; seed, the default, is not written). Display only: not the motion. */
  readonly colourScale: ColourScale;
  /** A motion to open and play (`motion=<url>`: same origin, or a server that allows CORS), or null. */
  readonly motion: string | null;
  /**
   * An OpenSim model to open and simulate instead of gait2392 (`model=<url>` of an .osim: same origin, or a
   * server that allows CORS; its meshes fetched beside it), or null. A dropped local file is not in the link.
   */
  readonly model: string | null;
  /**
   * With `model`: its actuators' controls by name, CoordinateActuators' and body actuators' (`u=name:control,...`,
   * multiples of each one's optimal force; the worker holds them within their control bounds), non-zero ones.
   * Without a model there are none.
   */
  readonly controls: Readonly<Record<string, number>>;
}

export const DEFAULT_STATE: UrlState = Object.freeze({
  excitations: Object.freeze({}),
  pelvis: 'fixed',
  preset: 'seed',
  activationDynamics: true,
  muscleModel: 'thelen',
  feet: 'hinge',
  stride: 0,
  balance: DEFAULT_BALANCE,
  steps: null,
  camera: null,
  view: 'bones',
  targets: null,
  pushes: Object.freeze([]) as readonly Push[],
  colourScale: 'seed',
  motion: null,
  model: null,
  controls: Object.freeze({}),
});

export interface Decoded {
  readonly state: UrlState;
  /** One line per thing ignored or changed, for the page's warning. */
  readonly warnings: readonly string[];
}

/** The hash's keys, in the order encodeHash writes them. */
const KEYS = [
  'a',
  'target',
  'pelvis',
  'preset',
  'muscle',
  'feet',
  'stride',
  'balance',
  'dynamics',
  'steps',
  'push',
  'colour',
  'cam',
  'view',
  'motion',
  'model',
  'u',
] as const;
type Key = (typeof KEYS)[number];

/** Longest hash read; the rest is dropped with a warning (a URL is no place for megabytes). */
export const MAX_HASH_LENGTH = 8000;
/** Most steps=N a URL may ask for (an hour at 1 kHz). */
export const MAX_STEPS = 3_600_000;
/** Longest motion URL taken. */
export const MAX_MOTION_URL = 2000;
/** Camera coordinates beyond this (m) are not a view of the body. */
const MAX_CAMERA = 100;
/** Longest piece of the input quoted back in a warning. */
const QUOTE_LENGTH = 40;

/** Strict decimal number: what String(number) writes for finite values, and ordinary hand-typed forms. */
const NUMBER = /^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/;

function quote(text: string): string {
  const short = text.length > QUOTE_LENGTH ? `${text.slice(0, QUOTE_LENGTH)}…` : text;
  return JSON.stringify(short);
}

function parseNumber(text: string): number | null {
  if (!NUMBER.test(text)) return null;
  const n = Number(text);
  return Number.isFinite(n) ? n : null;
}

function decodePart(part: string, warnings: string[]): string | null {
  try {
    return decodeURIComponent(part);
  } catch {
    warnings.push(`malformed escape in ${quote(part)}, ignored`);
    return null;
  }
}

/**
 * Reads a location.hash (with or without its leading '#') against the model's muscle ids and the pose
 * controller's coordinates (poseCoordinates: names and ranges; without them every target is unknown).
 */
export function decodeHash(
  hash: string,
  muscles: readonly string[],
  coordinates: readonly PoseCoordinate[] = [],
): Decoded {
  const warnings: string[] = [];
  let text = hash.startsWith('#') ? hash.slice(1) : hash;
  if (text.length > MAX_HASH_LENGTH) {
    warnings.push(`link longer than ${MAX_HASH_LENGTH} characters, the rest ignored`);
    text = text.slice(0, MAX_HASH_LENGTH);
  }
  // With a model the excitations are its muscles', which are not known until its file is read: any name.
  const forModel = text.split('&').some((part) => /^model(=|$)/.test(part));
  const excitationList: NamedValues = {
    noun: 'muscle',
    unit: '',
    ranges: forModel ? ANY_EXCITATION : new Map(muscles.map((m) => [m, [0, 1] as const])),
    dropZero: true,
  };
  const seen = new Set<Key>();
  let excitations: Record<string, number> = {};
  let pelvis: PelvisMode = DEFAULT_STATE.pelvis;
  let preset: Preset = DEFAULT_STATE.preset;
  let activationDynamics = DEFAULT_STATE.activationDynamics;
  let muscleModel: MuscleModelName = DEFAULT_STATE.muscleModel;
  let feet: Feet = DEFAULT_STATE.feet;
  let stride = DEFAULT_STATE.stride;
  let balance: Balance = DEFAULT_STATE.balance;
  let steps: number | null = null;
  let camera: CameraState | null = null;
  let view: BodyView = DEFAULT_STATE.view;
  let targets: Record<string, number> | null = null;
  let pushes: Push[] = [];
  let colourScale: ColourScale = DEFAULT_STATE.colourScale;
  let motion: string | null = null;
  let model: string | null = null;
  let controls: Record<string, number> = {};

  for (const raw of text.split('&')) {
    if (raw === '') continue;
    const eq = raw.indexOf('=');
    const rawKey = eq < 0 ? raw : raw.slice(0, eq);
    const key = decodePart(rawKey, warnings);
    const value = decodePart(eq < 0 ? '' : raw.slice(eq + 1), warnings);
    if (key === null || value === null) continue;
    if (!(KEYS as readonly string[]).includes(key)) {
      warnings.push(`unknown key ${quote(key)} ignored`);
      continue;
    }
    const k = key as Key;
    if (seen.has(k)) warnings.push(`key ${quote(k)} given twice, the last one kept`);
    seen.add(k);
    switch (k) {
      case 'a':
        excitations = decodeNamedValues(value, excitationList, warnings);
        break;
      case 'target':
        targets = decodeNamedValues(
          value,
          {
            noun: 'pose coordinate',
            unit: ' rad',
            ranges: new Map(coordinates.map((c) => [c.name, c.range])),
            dropZero: false,
          },
          warnings,
        );
        break;
      case 'pelvis':
        pelvis = pick(k, value, PELVIS_MODES, DEFAULT_STATE.pelvis, warnings);
        break;
      case 'preset':
        preset = pick(k, value, PRESETS, DEFAULT_STATE.preset, warnings);
        break;
      case 'muscle':
        muscleModel = pick(k, value, MUSCLE_MODELS, DEFAULT_STATE.muscleModel, warnings);
        break;
      case 'feet':
        feet = pick(k, value, FEET, DEFAULT_STATE.feet, warnings);
        break;
      case 'stride':
        stride = decodeStride(value, warnings);
        break;
      case 'balance':
        balance = pick(k, value, BALANCES, DEFAULT_STATE.balance, warnings);
        break;
      case 'dynamics':
        activationDynamics = pick(k, value, ['on', 'off'] as const, 'on', warnings) === 'on';
        break;
      case 'steps':
        steps = decodeSteps(value, warnings);
        break;
      case 'cam':
        camera = decodeCamera(value, warnings);
        break;
      case 'push':
        pushes = decodePushes(value, warnings);
        break;
      case 'view':
        view = pick(k, value, BODY_VIEWS, DEFAULT_STATE.view, warnings);
        break;
      case 'colour':
        colourScale = pick(k, value, COLOUR_SCALES, DEFAULT_STATE.colourScale, warnings);
        break;
      case 'motion':
        motion = decodeMotionUrl(value, warnings);
        break;
      case 'model':
        model = decodeMotionUrl(value, warnings, 'model');
        break;
      case 'u':
        controls = decodeNamedValues(
          value,
          { noun: 'actuator', unit: '', ranges: ANY_CONTROL, dropZero: true },
          warnings,
        );
        break;
      default: {
        const unreachable: never = k;
        throw new Error(`unhandled key ${unreachable}`);
      }
    }
  }
  if (forModel && model === null) {
    // The model key was there but no model is opened: the excitations are gait2392's after all.
    const known = new Set(muscles);
    for (const name of Object.keys(excitations)) {
      if (known.has(name)) continue;
      warnings.push(`unknown muscle ${quote(name)} ignored`);
      delete excitations[name];
    }
  }
  if (model === null && Object.keys(controls).length > 0) {
    warnings.push("u: actuator controls are a loaded model's, and no model is opened: ignored");
    controls = {};
  }
  if (pelvis === 'fixed' && pushes.some((p) => p.body === 'pelvis')) {
    warnings.push('push: the pelvis is fixed, its pushes ignored');
    pushes = pushes.filter((p) => p.body !== 'pelvis');
  }
  if (pelvis === 'fixed' && stride !== 0) {
    warnings.push(
      'stride: the pelvis is fixed (the stride is where the feet stand, with pelvis=free), ignored',
    );
    stride = 0;
  }
  if (pelvis === 'fixed' && balance !== DEFAULT_STATE.balance) {
    warnings.push('balance: the pelvis is fixed (the balance stands the body, with pelvis=free), ignored');
    balance = DEFAULT_STATE.balance;
  }
  if (feet !== 'subtalar' && pushes.some((p) => p.body.startsWith('talus_'))) {
    warnings.push('push: a talus is a body of subtalar feet only (feet=subtalar), its pushes ignored');
    pushes = pushes.filter((p) => !p.body.startsWith('talus_'));
  }
  return {
    state: {
      excitations,
      pelvis,
      preset,
      activationDynamics,
      muscleModel,
      feet,
      stride,
      balance,
      steps,
      camera,
      view,
      targets,
      pushes,
      colourScale,
      motion,
      model,
      controls,
    },
    warnings,
  };
}

/** `stride=M`: a number of metres within MAX_STRIDE, else 0 with a warning. */
function decodeStride(value: string, warnings: string[]): number {
  const stride = value.trim() === '' ? Number.NaN : Number(value);
  if (Math.abs(stride) <= MAX_STRIDE) return stride === 0 ? 0 : stride;
  warnings.push(`stride: ${quote(value)} is not a stride in -${MAX_STRIDE}..${MAX_STRIDE} m, using 0`);
  return 0;
}

function pick<T extends string>(
  key: string,
  value: string,
  choices: readonly T[],
  fallback: T,
  warnings: string[],
): T {
  if ((choices as readonly string[]).includes(value)) return value as T;
  warnings.push(`${key}: ${quote(value)} is not ${choices.join(' or ')}, using ${fallback}`);
  return fallback;
}

/** Longest muscle name a model link's `a=` takes (OpenSim names are short; a URL is no place for essays). */
const MAX_NAME_LENGTH = 200;

/** Every name (up to MAX_NAME_LENGTH characters) with the excitations' range: a model link's `a=`. */
const ANY_EXCITATION: Pick<ReadonlyMap<string, readonly [number, number]>, 'get'> = {
  get: (name: string) => (name.length <= MAX_NAME_LENGTH ? ([0, 1] as const) : undefined),
};

/** Every name (up to MAX_NAME_LENGTH characters), any finite control: the worker holds it within its bounds. */
const ANY_CONTROL: Pick<ReadonlyMap<string, readonly [number, number]>, 'get'> = {
  get: (name: string) =>
    name.length <= MAX_NAME_LENGTH
      ? ([Number.NEGATIVE_INFINITY, Number.POSITIVE_INFINITY] as const)
      : undefined,
};

/** What a `name:number,...` list holds: its names with their ranges, for the warnings a noun and a unit. */
interface NamedValues {
  readonly noun: string;
  readonly unit: string;
  readonly ranges: Pick<ReadonlyMap<string, readonly [number, number]>, 'get'>;
  /** A value of 0 means the name is left out (excitations: only non-zero ones are kept). */
  readonly dropZero: boolean;
}

/** Decodes `name:number,...`: unknown names and non-numbers dropped, values clamped to their range, each named. */
function decodeNamedValues(value: string, kind: NamedValues, warnings: string[]): Record<string, number> {
  const out: Record<string, number> = {};
  for (const item of value.split(',')) {
    if (item === '') continue;
    const colon = item.indexOf(':');
    const name = colon < 0 ? item : item.slice(0, colon);
    const text = colon < 0 ? '' : item.slice(colon + 1);
    const range = kind.ranges.get(name);
    if (!range) {
      warnings.push(`unknown ${kind.noun} ${quote(name)} ignored`);
      continue;
    }
    const n = parseNumber(text);
    if (n === null) {
      warnings.push(`${name}: ${quote(text)} is not a number, ignored`);
      continue;
    }
    let x = n;
    if (x < range[0] || x > range[1]) {
      x = Math.min(range[1], Math.max(range[0], x));
      warnings.push(`${name}: ${text}${kind.unit} is outside ${range[0]}..${range[1]}, clamped to ${x}`);
    }
    if (Object.hasOwn(out, name)) warnings.push(`${name} given twice, the last one kept`);
    if (kind.dropZero && x === 0) delete out[name];
    else out[name] = x;
  }
  return out;
}

function decodeSteps(value: string, warnings: string[]): number | null {
  const n = parseNumber(value);
  if (n === null || !Number.isInteger(n) || n < 0 || n > MAX_STEPS) {
    warnings.push(`steps: ${quote(value)} is not a whole number of steps in 0..${MAX_STEPS}, ignored`);
    return null;
  }
  return n;
}

function decodeCamera(value: string, warnings: string[]): CameraState | null {
  const parts = value.split(',');
  const numbers = parts.map(parseNumber);
  if (parts.length !== 6 || numbers.some((n) => n === null || Math.abs(n) > MAX_CAMERA)) {
    warnings.push(`cam: ${quote(value)} is not six numbers within ±${MAX_CAMERA} m, ignored`);
    return null;
  }
  const [px, py, pz, tx, ty, tz] = numbers as number[];
  return { position: [px!, py!, pz!], target: [tx!, ty!, tz!] };
}

/**
 * A motion URL: relative (to the page) or http(s), at most MAX_MOTION_URL characters. Whether it can be fetched
 * is the page's to find out (and to say).
 */
function decodeMotionUrl(value: string, warnings: string[], key = 'motion'): string | null {
  if (value === '' || value.length > MAX_MOTION_URL) {
    warnings.push(`${key}: a URL of 1..${MAX_MOTION_URL} characters is needed, ignored`);
    return null;
  }
  const scheme = /^([a-z][a-z0-9+.-]*):/i.exec(value)?.[1]?.toLowerCase();
  if (scheme !== undefined && scheme !== 'http' && scheme !== 'https') {
    warnings.push(`${key}: ${quote(value)} is not an http(s) or relative URL, ignored`);
    return null;
  }
  return value;
}

export function configOf(state: UrlState): SimConfig {
  return {
    pelvis: state.pelvis,
    preset: state.preset,
    activationDynamics: state.activationDynamics,
    muscleModel: state.muscleModel,
    feet: state.feet,
    ...(state.pelvis === 'free' && state.stride !== 0 ? { stride: state.stride } : {}),
    ...(state.pelvis === 'free' && state.balance !== DEFAULT_STATE.balance ? { balance: state.balance } : {}),
  };
}

/**
 * The run a state describes: its config and excitations from t = 0, stopping at its step if it has one. gait2392's
 * run: with a model the excitations are the model's, and gait2392 runs without any while it waits.
 */
export function runOf(state: UrlState): RunSpec {
  return {
    config: configOf(state),
    excitations: state.model === null ? state.excitations : {},
    stopAt: state.steps,
    targets: state.targets,
    pushes: state.pushes,
  };
}

/** `step:body:fx:fy:fz:duration` items, comma-separated; bad ones dropped with a warning; sorted by step. */
function decodePushes(value: string, warnings: string[]): Push[] {
  const out: Push[] = [];
  for (const item of value.split(',')) {
    if (item === '') continue;
    const parts = item.split(':');
    const numbers = [parts[0], parts[2], parts[3], parts[4], parts[5]].map((p) =>
      p !== undefined && /^-?\d+(\.\d+)?(e-?\d+)?$/i.test(p) ? Number(p) : Number.NaN,
    );
    const [step, fx, fy, fz, duration] = numbers as [number, number, number, number, number];
    const body = parts[1] ?? '';
    if (
      parts.length !== 6 ||
      !Number.isSafeInteger(step) ||
      step < 0 ||
      !(SUBTALAR_BODIES as readonly string[]).includes(body) ||
      ![fx, fy, fz].every((f) => Number.isFinite(f) && Math.abs(f) <= MAX_PUSH_FORCE) ||
      !(duration > 0 && duration <= MAX_PUSH_DURATION)
    ) {
      warnings.push(
        `push: ${quote(item)} is not step:body:fx:fy:fz:duration (a whole step, a body of the ragdoll, newtons within ±${MAX_PUSH_FORCE}, seconds in (0, ${MAX_PUSH_DURATION}]), ignored`,
      );
      continue;
    }
    if (out.length >= MAX_PUSHES) {
      warnings.push(`push: more than ${MAX_PUSHES} pushes, the rest ignored`);
      break;
    }
    out.push({ step, body, force: [fx, fy, fz], duration });
  }
  return out.sort((a, b) => a.step - b.step);
}

/**
 * An excitation as the panel keeps it: clamped to 0..1, three decimals (what a slider or a typed number can
 * mean), and the double nearest that decimal, so the URL shows "0.35", never "0.35000000000000003".
 */
export function quantiseExcitation(v: number): number {
  if (!Number.isFinite(v)) return 0;
  return Math.round(Math.min(1, Math.max(0, v)) * 1000) / 1000;
}

/** Targets are kept to 1e-4 rad (0.006 deg): finer than a slider can set, short in the link. */
export function quantiseTarget(q: number): number {
  return Math.round(q * 10_000) / 10_000 + 0;
}

/**
 * A name as the hash writes it: escaped where it holds anything but letters, digits, `_`, `.` and `-` (`&`, `#`,
 * `%`, spaces). A name holding `,` or `:` cannot be listed (the list is split after unescaping): it reads back
 * as an unknown muscle, said when the model opens.
 */
function escapeName(name: string): string {
  return /^[A-Za-z0-9_.-]*$/.test(name) ? name : encodeURIComponent(name);
}

/** Camera coordinates are written to the millimetre. */
const round3 = (v: number) => Math.round(v * 1000) / 1000 + 0;

/**
 * The hash for a state (with its '#'). Excitations in `order` (the model's muscle order), then any others by name
 * (a model's muscles before its file is read), only non-zero ones, each written exactly (String(number) reads back
 * to the same double), a name escaped where it holds a character the list uses.
 */
export function encodeHash(state: UrlState, order: readonly string[]): string {
  const parts: string[] = [];
  const known = new Set(order);
  const names = [
    ...order,
    ...Object.keys(state.excitations)
      .filter((n) => !known.has(n))
      .sort(),
  ];
  const a = names
    .filter((name) => Object.hasOwn(state.excitations, name) && state.excitations[name]! > 0)
    .map((name) => `${escapeName(name)}:${String(state.excitations[name])}`);
  if (a.length > 0) parts.push(`a=${a.join(',')}`);
  if (state.targets !== null) {
    // Sorted by name, so the same targets always make the same link; each value written exactly.
    const t = Object.keys(state.targets)
      .sort()
      .map((name) => `${name}:${String(state.targets![name])}`);
    parts.push(`target=${t.join(',')}`);
  }
  parts.push(`pelvis=${state.pelvis}`, `preset=${state.preset}`);
  if (state.muscleModel !== DEFAULT_STATE.muscleModel) parts.push(`muscle=${state.muscleModel}`);
  if (state.feet !== DEFAULT_STATE.feet) parts.push(`feet=${state.feet}`);
  if (state.pelvis === 'free' && state.stride !== 0) parts.push(`stride=${String(state.stride)}`);
  if (state.pelvis === 'free' && state.balance !== DEFAULT_STATE.balance)
    parts.push(`balance=${state.balance}`);
  if (!state.activationDynamics) parts.push('dynamics=off');
  if (state.steps !== null) parts.push(`steps=${state.steps}`);
  if (state.pushes.length > 0) {
    const p = state.pushes.map((x) => [x.step, x.body, ...x.force, x.duration].map(String).join(':'));
    parts.push(`push=${p.join(',')}`);
  }
  if (state.colourScale !== DEFAULT_STATE.colourScale) parts.push(`colour=${state.colourScale}`);
  if (state.camera !== null) {
    const c = [...state.camera.position, ...state.camera.target].map(round3);
    parts.push(`cam=${c.join(',')}`);
  }
  if (state.view !== DEFAULT_STATE.view) parts.push(`view=${state.view}`);
  if (state.motion !== null) parts.push(`motion=${encodeURIComponent(state.motion)}`);
  if (state.model !== null) parts.push(`model=${encodeURIComponent(state.model)}`);
  const u = Object.keys(state.controls)
    .filter((name) => state.controls[name] !== 0)
    .sort()
    .map((name) => `${escapeName(name)}:${String(state.controls[name])}`);
  if (state.model !== null && u.length > 0) parts.push(`u=${u.join(',')}`);
  return `#${parts.join('&')}`;
}
