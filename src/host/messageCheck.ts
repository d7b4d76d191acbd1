// The worker's boundary: every page message is checked field by field (types, finiteness, ranges, known muscle
// and coordinate names, whether it needs `init` first) before the host acts on it. A bad message is refused
// whole with a Rejection naming its type and field, so the host's state stays as it was.
import { ModelError, parseAnyModel, parseModel } from '../model/load.ts';
import { checkMuscleModel, MuscleModelError } from '../model/muscle/choice.ts';
import { poseCoordinates } from '../model/ragdoll/poseCoordinates.ts';
import { SUBTALAR_BODIES } from '../model/ragdoll/spec.ts';
import type { AnyModel, Model } from '../model/schema.ts';
import {
  BALANCES,
  FEET,
  type FrameBuffers,
  MAX_CONTACT_MESH_BYTES,
  MAX_MODEL_CHARS,
  MAX_MOTION_CHARS,
  MAX_PUSH_DURATION,
  MAX_PUSH_FORCE,
  MAX_PUSHES,
  MAX_STRIDE,
  MUSCLE_MODELS,
  PELVIS_MODES,
  PRESETS,
  type RunSpec,
  type SimConfig,
  type ToWorker,
  unhandled,
} from './protocol.ts';

/** Slowest and fastest speed factors accepted (the page's slider spans 0.05..2). */
export const SPEED_RANGE: readonly [number, number] = [0.01, 4];
/** Most steps one `step` message runs; the worker does nothing else meanwhile (20 s simulated at 2 ms). */
export const MAX_STEP_COUNT = 10_000;
/**
 * How far past its range a target is still taken (then clamped to the range, as the controller clamps): the
 * page's sliders quantise to 1e-4 rad, which can step past a range's end by 5e-5 rad.
 */
export const TARGET_RANGE_SLACK = 1e-3;
/** Longest file name a `motion` message may give. */
export const MAX_NAME_LENGTH = 1000;

const TYPES = {
  init: true,
  setExcitations: true,
  setTargets: true,
  poseControl: true,
  restart: true,
  pause: true,
  step: true,
  speed: true,
  release: true,
  push: true,
  recording: true,
  motion: true,
  playback: true,
  closeMotion: true,
  openModel: true,
  closeModel: true,
  setControls: true,
} as const satisfies Record<ToWorker['type'], true>;
type MessageType = keyof typeof TYPES;
const TYPE_LIST = Object.keys(TYPES).join(', ');

/** A refused page message: its type (null when it had none), the path of the bad field, and what was wrong. */
export class Rejection extends Error {
  override name = 'Rejection';
  constructor(
    readonly request: string | null,
    readonly field: string,
    readonly problem: string,
  ) {
    super(`${request ?? 'message'}${field === '' ? '' : `.${field}`}: ${problem}`);
  }
}

/** The names a message may use, from the model the simulation is built from. */
export interface Known {
  readonly muscles: ReadonlySet<string>;
  /** Whether init brought the Millard model (runs with the 'millard' muscle model need it). */
  readonly millard: boolean;
  /** Pose-controlled coordinates and their ranges (rad), as the controller and the page's sliders have them. */
  readonly coordinates: ReadonlyMap<string, readonly [number, number]>;
  /** The ragdoll's bodies on either feet (what a push may push; a talus only on subtalar feet). */
  readonly bodies: readonly string[];
  /** A loaded model's actuators, CoordinateActuators and body actuators (absent: none, or gait2392 runs). */
  readonly actuators?: ReadonlySet<string>;
}

export function knownOf(model: Model, millard = false): Known {
  return {
    muscles: new Set(model.muscles.map((m) => m.name)),
    millard,
    coordinates: new Map(poseCoordinates(model).map((c) => [c.name, c.range])),
    bodies: [...SUBTALAR_BODIES],
  };
}

export interface Checked {
  readonly message: ToWorker;
  /** For `init`: the names its model brings (the host keeps them for the messages that follow). */
  readonly known: Known | null;
}

/**
 * The message as the host may act on it, or a Rejection. `known` is null before a simulation is built (then
 * only init, pause, speed and release are taken).
 */
export function checkMessage(raw: unknown, known: Known | null): Checked {
  if (!isPlainObject(raw)) {
    throw new Rejection(null, '', `a page message must be an object with a string type, got ${show(raw)}`);
  }
  const type = own(raw, 'type');
  if (typeof type !== 'string' || !Object.hasOwn(TYPES, type)) {
    throw new Rejection(null, 'type', `unknown message type ${show(type)} (expected one of ${TYPE_LIST})`);
  }
  const c = new Reader(type as MessageType);
  return c.message(raw, known);
}

class Reader {
  constructor(private readonly request: MessageType) {}

  private fail(field: string, problem: string): never {
    throw new Rejection(this.request, field, problem);
  }

  message(raw: Readonly<Record<string, unknown>>, known: Known | null): Checked {
    const type = this.request;
    const built = (): Known => {
      if (!known) this.fail('', 'the simulation is not built yet (send init first)');
      return known;
    };
    const plain = (message: ToWorker): Checked => ({ message, known: null });
    switch (type) {
      case 'init': {
        const o = this.fields('', raw, ['type', 'model', 'run', 'paused', 'speed'], ['millardModel']);
        const paused = this.boolean('paused', own(o, 'paused'));
        const speed = this.speed('speed', own(o, 'speed'));
        const model = this.model('model', own(o, 'model'));
        const rawMillard = own(o, 'millardModel');
        const millardModel =
          rawMillard === undefined || rawMillard === null
            ? null
            : this.millardModel('millardModel', rawMillard, model);
        const names = knownOf(model, millardModel !== null);
        return {
          message: { type, model, millardModel, run: this.run('run', own(o, 'run'), names), paused, speed },
          known: names,
        };
      }
      case 'restart': {
        const o = this.fields('', raw, ['type', 'run']);
        return plain({ type, run: this.run('run', own(o, 'run'), built()) });
      }
      case 'setExcitations': {
        const o = this.fields('', raw, ['type', 'excitations']);
        return plain({ type, excitations: this.excitations('excitations', own(o, 'excitations'), built()) });
      }
      case 'setTargets': {
        const o = this.fields('', raw, ['type', 'targets']);
        return plain({ type, targets: this.targets('targets', own(o, 'targets'), built()) });
      }
      case 'poseControl': {
        const o = this.fields('', raw, ['type', 'enabled']);
        const enabled = this.boolean('enabled', own(o, 'enabled'));
        built();
        return plain({ type, enabled });
      }
      case 'pause': {
        const o = this.fields('', raw, ['type', 'paused']);
        return plain({ type, paused: this.boolean('paused', own(o, 'paused')) });
      }
      case 'step': {
        const o = this.fields('', raw, ['type', 'count']);
        const count = this.whole('count', own(o, 'count'), MAX_STEP_COUNT, 'steps');
        built();
        return plain({ type, count });
      }
      case 'speed': {
        const o = this.fields('', raw, ['type', 'speed']);
        return plain({ type, speed: this.speed('speed', own(o, 'speed')) });
      }
      case 'release': {
        const o = this.fields('', raw, ['type', 'frame']);
        return plain({ type, frame: this.frame('frame', own(o, 'frame')) });
      }
      case 'push': {
        const o = this.fields('', raw, ['type', 'body', 'force', 'duration']);
        const { body, force, duration } = this.push('', o, built());
        return plain({ type, body, force, duration });
      }
      case 'recording': {
        const o = this.fields('', raw, ['type', 'id']);
        const id = own(o, 'id');
        if (typeof id !== 'number' || !Number.isSafeInteger(id) || id < 0) {
          this.fail(
            'id',
            `${show(id)} is not a request id (a whole number in 0..${Number.MAX_SAFE_INTEGER})`,
          );
        }
        built();
        return plain({ type, id });
      }
      case 'motion': {
        const o = this.fields('', raw, ['type', 'text', 'name']);
        const text = own(o, 'text');
        if (typeof text !== 'string' || text.length > MAX_MOTION_CHARS) {
          this.fail(
            'text',
            `must be a motion file's text of at most ${MAX_MOTION_CHARS} characters, got ${show(text)}`,
          );
        }
        const name = own(o, 'name');
        if (typeof name !== 'string' || name.length > MAX_NAME_LENGTH) {
          this.fail(
            'name',
            `must be a file name of at most ${MAX_NAME_LENGTH} characters, got ${show(name)}`,
          );
        }
        built();
        return plain({ type, text, name });
      }
      case 'playback': {
        const o = this.fields('', raw, ['type'], ['playing', 'time', 'speed', 'loop']);
        const out: {
          -readonly [K in keyof Extract<ToWorker, { type: 'playback' }>]: Extract<
            ToWorker,
            { type: 'playback' }
          >[K];
        } = { type };
        if (own(o, 'playing') !== undefined) out.playing = this.boolean('playing', own(o, 'playing'));
        if (own(o, 'loop') !== undefined) out.loop = this.boolean('loop', own(o, 'loop'));
        if (own(o, 'speed') !== undefined) out.speed = this.speed('speed', own(o, 'speed'));
        const time = own(o, 'time');
        if (time !== undefined) {
          if (typeof time !== 'number' || !Number.isFinite(time)) {
            this.fail('time', `${show(time)} is not a finite time in seconds`);
          }
          out.time = time;
        }
        built();
        return plain(out);
      }
      case 'closeMotion': {
        this.fields('', raw, ['type']);
        built();
        return plain({ type });
      }
      case 'openModel': {
        const o = this.fields(
          '',
          raw,
          ['type', 'text', 'name', 'pelvis', 'excitations', 'controls', 'stopAt'],
          ['contactMeshes'],
        );
        const text = own(o, 'text');
        if (typeof text !== 'string' || text.length > MAX_MODEL_CHARS) {
          this.fail(
            'text',
            `must be an .osim file's text of at most ${MAX_MODEL_CHARS} characters, got ${show(text)}`,
          );
        }
        const name = own(o, 'name');
        if (typeof name !== 'string' || name.length > MAX_NAME_LENGTH) {
          this.fail(
            'name',
            `must be a file name of at most ${MAX_NAME_LENGTH} characters, got ${show(name)}`,
          );
        }
        const pelvis = this.choice('pelvis', own(o, 'pelvis'), PELVIS_MODES);
        // The model's muscles are known only once it is read: the names are checked then (unknown ones said).
        const excitations = this.record(
          'excitations',
          own(o, 'excitations'),
          'muscle names to excitations in 0..1',
        );
        for (const [m, u] of Object.entries(excitations)) {
          if (typeof u !== 'number' || !(u >= 0 && u <= 1))
            this.fail(join('excitations', m), `${show(u)} is not an excitation in 0..1`);
        }
        const controls = this.record('controls', own(o, 'controls'), 'actuator names to controls');
        for (const [a, u] of Object.entries(controls)) {
          if (typeof u !== 'number' || !Number.isFinite(u))
            this.fail(join('controls', a), `${show(u)} is not a finite control`);
        }
        const rawStop = own(o, 'stopAt');
        const stopAt =
          rawStop === null ? null : this.whole('stopAt', rawStop, Number.MAX_SAFE_INTEGER, 'steps');
        const meshes = Object.hasOwn(o, 'contactMeshes')
          ? this.record('contactMeshes', own(o, 'contactMeshes'), 'mesh file names to their bytes')
          : null;
        let bytes = 0;
        for (const [file, b] of Object.entries(meshes ?? {})) {
          if (file.length > MAX_NAME_LENGTH || !(b instanceof Uint8Array))
            this.fail(join('contactMeshes', file), `must be a file's bytes (a Uint8Array), got ${show(b)}`);
          bytes += b.byteLength;
        }
        if (bytes > MAX_CONTACT_MESH_BYTES)
          this.fail('contactMeshes', `${bytes} bytes is more than ${MAX_CONTACT_MESH_BYTES} in all`);
        built();
        return plain({
          type,
          text,
          name,
          pelvis,
          excitations: excitations as Record<string, number>,
          controls: controls as Record<string, number>,
          stopAt,
          ...(meshes === null ? {} : { contactMeshes: meshes as Record<string, Uint8Array> }),
        });
      }
      case 'closeModel': {
        this.fields('', raw, ['type']);
        built();
        return plain({ type });
      }
      case 'setControls': {
        const o = this.fields('', raw, ['type', 'controls']);
        const names = built().actuators ?? new Set<string>();
        const controls = this.record('controls', own(o, 'controls'), 'actuator names to controls');
        for (const [a, u] of Object.entries(controls)) {
          if (!names.has(a)) {
            this.fail(
              join('controls', a),
              names.size === 0
                ? 'no actuator runs (only a loaded model has them)'
                : `no actuator of the model is called ${show(a)}`,
            );
          }
          if (typeof u !== 'number' || !Number.isFinite(u))
            this.fail(join('controls', a), `${show(u)} is not a finite control`);
        }
        return plain({ type, controls: controls as Record<string, number> });
      }
      default:
        return unhandled(type);
    }
  }

  /** A plain object with exactly the `required` keys, plus any of `optional`. */
  private fields(
    at: string,
    value: unknown,
    required: readonly string[],
    optional: readonly string[] = [],
  ): Readonly<Record<string, unknown>> {
    if (!isPlainObject(value)) this.fail(at, `must be an object, got ${show(value)}`);
    for (const key of Object.keys(value)) {
      if (!required.includes(key) && !optional.includes(key)) {
        const expected = [...required, ...optional].filter((k) => k !== 'type').join(', ');
        this.fail(join(at, key), `unknown field (expected ${expected})`);
      }
    }
    for (const key of required) if (!Object.hasOwn(value, key)) this.fail(join(at, key), 'missing');
    return value;
  }

  /** A plain object used as a name -> value map (its entries are checked by the caller). */
  private record(at: string, value: unknown, what: string): Readonly<Record<string, unknown>> {
    if (!isPlainObject(value)) this.fail(at, `must be an object mapping ${what}, got ${show(value)}`);
    return value;
  }

  private boolean(at: string, value: unknown): boolean {
    if (typeof value !== 'boolean') this.fail(at, `must be true or false, got ${show(value)}`);
    return value;
  }

  private whole(at: string, value: unknown, max: number, unit: string): number {
    if (typeof value !== 'number' || !Number.isInteger(value) || value < 0 || value > max) {
      this.fail(at, `${show(value)} is not a whole number of ${unit} in 0..${max}`);
    }
    return value;
  }

  private speed(at: string, value: unknown): number {
    const [lo, hi] = SPEED_RANGE;
    if (typeof value !== 'number' || !(value >= lo && value <= hi)) {
      this.fail(at, `${show(value)} is not a speed factor in ${lo}..${hi}`);
    }
    return value;
  }

  private choice<T extends string>(at: string, value: unknown, choices: readonly T[]): T {
    if (typeof value !== 'string' || !(choices as readonly string[]).includes(value)) {
      this.fail(at, `${show(value)} is not one of ${choices.join('|')}`);
    }
    return value as T;
  }

  private model(at: string, value: unknown): Model {
    try {
      return parseModel(value);
    } catch (e) {
      if (e instanceof ModelError) this.fail(at, `invalid model: ${e.issues.slice(0, 3).join('; ')}`);
      this.fail(at, `invalid model: ${e instanceof Error ? e.message : 'unreadable'}`);
    }
  }

  /** The Millard model file: valid, and the Thelen model's muscles and paths as Millard2012EquilibriumMuscles. */
  private millardModel(at: string, value: unknown, model: Model): AnyModel {
    let millard: AnyModel;
    try {
      millard = parseAnyModel(value);
    } catch (e) {
      if (e instanceof ModelError) this.fail(at, `invalid model: ${e.issues.slice(0, 3).join('; ')}`);
      this.fail(at, `invalid model: ${e instanceof Error ? e.message : 'unreadable'}`);
    }
    try {
      checkMuscleModel(millard, model, 'Millard2012EquilibriumMuscle');
    } catch (e) {
      if (e instanceof MuscleModelError) this.fail(at, e.message);
      throw e;
    }
    return millard;
  }

  private config(at: string, value: unknown, known: Known): SimConfig {
    const o = this.fields(
      at,
      value,
      ['pelvis', 'preset', 'activationDynamics', 'muscleModel', 'feet'],
      ['stride', 'balance'],
    );
    const muscleModel = this.choice(join(at, 'muscleModel'), own(o, 'muscleModel'), MUSCLE_MODELS);
    if (muscleModel === 'millard' && !known.millard) {
      this.fail(join(at, 'muscleModel'), '"millard" needs the Millard model, which init did not bring');
    }
    return {
      pelvis: this.choice(join(at, 'pelvis'), own(o, 'pelvis'), PELVIS_MODES),
      preset: this.choice(join(at, 'preset'), own(o, 'preset'), PRESETS),
      activationDynamics: this.boolean(join(at, 'activationDynamics'), own(o, 'activationDynamics')),
      muscleModel,
      feet: this.choice(join(at, 'feet'), own(o, 'feet'), FEET),
      ...(own(o, 'stride') === undefined
        ? {}
        : { stride: this.stride(join(at, 'stride'), own(o, 'stride')) }),
      ...(own(o, 'balance') === undefined
        ? {}
        : { balance: this.choice(join(at, 'balance'), own(o, 'balance'), BALANCES) }),
    };
  }

  private stride(at: string, value: unknown): number {
    if (typeof value !== 'number' || !(Math.abs(value) <= MAX_STRIDE)) {
      this.fail(at, `${show(value)} is not a stride in -${MAX_STRIDE}..${MAX_STRIDE} m`);
    }
    return value;
  }

  private run(at: string, value: unknown, known: Known): RunSpec {
    const o = this.fields(at, value, ['config', 'excitations', 'stopAt'], ['targets', 'pushes']);
    const config = this.config(join(at, 'config'), own(o, 'config'), known);
    const excitations = this.excitations(join(at, 'excitations'), own(o, 'excitations'), known);
    const rawStop = own(o, 'stopAt');
    const stopAt =
      rawStop === null ? null : this.whole(join(at, 'stopAt'), rawStop, Number.MAX_SAFE_INTEGER, 'steps');
    const rawTargets = own(o, 'targets');
    const targets =
      rawTargets === undefined || rawTargets === null
        ? rawTargets
        : this.targets(join(at, 'targets'), rawTargets, known);
    const rawPushes = own(o, 'pushes');
    const run: RunSpec =
      targets === undefined ? { config, excitations, stopAt } : { config, excitations, stopAt, targets };
    if (rawPushes === undefined) return run;
    const pushesAt = join(at, 'pushes');
    if (!Array.isArray(rawPushes) || rawPushes.length > MAX_PUSHES) {
      this.fail(pushesAt, `must be a list of at most ${MAX_PUSHES} pushes, got ${show(rawPushes)}`);
    }
    const pushes = rawPushes.map((p, i) => {
      const f = join(pushesAt, String(i));
      const o = this.fields(f, p, ['step', 'body', 'force', 'duration']);
      const step = this.whole(join(f, 'step'), own(o, 'step'), Number.MAX_SAFE_INTEGER, 'steps');
      return { step, ...this.push(f, o, known) };
    });
    if (pushes.some((p) => p.body === 'pelvis') && config.pelvis === 'fixed') {
      this.fail(pushesAt, 'the pelvis is fixed: only a free pelvis can be pushed');
    }
    const talus = pushes.find((p) => p.body.startsWith('talus_'));
    if (talus && config.feet !== 'subtalar') {
      this.fail(pushesAt, `${talus.body} is a body of subtalar feet only, and these feet are ${config.feet}`);
    }
    return { ...run, pushes };
  }

  /** A push's body, force and duration (fields of `o`, at `at`). */
  private push(
    at: string,
    o: Readonly<Record<string, unknown>>,
    known: Known,
  ): { body: string; force: [number, number, number]; duration: number } {
    const body = own(o, 'body');
    if (typeof body !== 'string' || !known.bodies.includes(body)) {
      this.fail(
        join(at, 'body'),
        `${show(body)} is not a body of the ragdoll (expected one of ${known.bodies.join(', ')})`,
      );
    }
    const force = own(o, 'force');
    if (
      !Array.isArray(force) ||
      force.length !== 3 ||
      !force.every((f) => typeof f === 'number' && Number.isFinite(f) && Math.abs(f) <= MAX_PUSH_FORCE)
    ) {
      this.fail(
        join(at, 'force'),
        `must be [fx, fy, fz] in newtons, each within ±${MAX_PUSH_FORCE}, got ${show(force)}`,
      );
    }
    const duration = own(o, 'duration');
    if (typeof duration !== 'number' || !(duration > 0 && duration <= MAX_PUSH_DURATION)) {
      this.fail(
        join(at, 'duration'),
        `${show(duration)} is not a duration in seconds in (0, ${MAX_PUSH_DURATION}]`,
      );
    }
    return { body, force: [force[0], force[1], force[2]], duration };
  }

  private excitations(at: string, value: unknown, known: Known): Record<string, number> {
    const o = this.record(at, value, 'muscle names to excitations in 0..1');
    for (const [name, u] of Object.entries(o)) {
      const f = join(at, name);
      if (!known.muscles.has(name)) this.fail(f, `no muscle of the model is called ${show(name)}`);
      if (typeof u !== 'number' || !(u >= 0 && u <= 1))
        this.fail(f, `${show(u)} is not an excitation in 0..1`);
    }
    return o as Record<string, number>;
  }

  private targets(at: string, value: unknown, known: Known): Record<string, number> {
    const o = this.record(at, value, 'coordinate names to angles in radians');
    for (const [name, q] of Object.entries(o)) {
      const f = join(at, name);
      const range = known.coordinates.get(name);
      if (!range) {
        this.fail(
          f,
          `${show(name)} is not a muscle-driven coordinate (expected one of ${[...known.coordinates.keys()].join(', ')})`,
        );
      }
      if (typeof q !== 'number' || !Number.isFinite(q))
        this.fail(f, `${show(q)} is not a finite angle in radians`);
      const [lo, hi] = range;
      if (q < lo - TARGET_RANGE_SLACK || q > hi + TARGET_RANGE_SLACK) {
        this.fail(
          f,
          `${q} rad is outside ${name}'s range ${rad(lo)}..${rad(hi)} rad (${deg(lo)}..${deg(hi)} deg)`,
        );
      }
    }
    return o as Record<string, number>;
  }

  /** Four typed arrays on four distinct, transferable (not shared) buffers; whether they fit is the host's call. */
  private frame(at: string, value: unknown): FrameBuffers {
    const o = this.fields(at, value, ['bodies', 'points', 'muscles', 'coordinates', 'balance']);
    const buffers = new Set<ArrayBuffer>();
    for (const [key, type] of [
      ['bodies', Float32Array],
      ['points', Float32Array],
      ['muscles', Float32Array],
      ['coordinates', Float64Array],
      ['balance', Float32Array],
    ] as const) {
      const a = own(o, key);
      if (!(a instanceof type) || !(a.buffer instanceof ArrayBuffer)) {
        this.fail(join(at, key), `must be a ${type.name} on an ArrayBuffer, got ${show(a)}`);
      }
      if (buffers.has(a.buffer))
        this.fail(join(at, key), 'shares its buffer with another array of the frame');
      buffers.add(a.buffer);
    }
    return o as unknown as FrameBuffers;
  }
}

/** An object as structured cloning delivers one: not null, not an array, not a typed array or other class. */
function isPlainObject(value: unknown): value is Readonly<Record<string, unknown>> {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) return false;
  const proto: unknown = Object.getPrototypeOf(value);
  return proto === Object.prototype || proto === null;
}

/** An own property (never one inherited from Object.prototype, e.g. `constructor`). */
function own(o: Readonly<Record<string, unknown>>, key: string): unknown {
  return Object.hasOwn(o, key) ? o[key] : undefined;
}

/** `at.key`, the key quoted when it is not a plain identifier (and cut when long: junk can be any size). */
function join(at: string, key: string): string {
  const k = /^[A-Za-z_$][\w$]*$/.test(key) ? key : JSON.stringify(cut(key));
  if (at === '') return k;
  return k.startsWith('"') ? `${at}[${k}]` : `${at}.${k}`;
}

function cut(text: string): string {
  return text.length > 40 ? `${text.slice(0, 40)}...` : text;
}

/** A value as a reason shows it: numbers and short strings as they are, anything else by its kind. */
function show(value: unknown): string {
  if (typeof value === 'number') return Object.is(value, -0) ? '-0' : String(value);
  if (typeof value === 'string') return JSON.stringify(cut(value));
  if (typeof value === 'boolean' || value === null || value === undefined) return String(value);
  if (typeof value === 'bigint') return `${value}n`;
  if (Array.isArray(value)) return 'an array';
  if (typeof value === 'object') {
    const kind = Object.prototype.toString.call(value).slice(8, -1);
    return kind === 'Object' ? 'an object' : `a ${kind}`;
  }
  return `a ${typeof value}`;
}

const rad = (x: number) => String(Number(x.toFixed(4)));
const deg = (x: number) => String(Number(((x * 180) / Math.PI).toFixed(1)));
