// Messages between the page and the simulation worker: one discriminated union per direction, typed post
// functions on both ends, and the frame buffers that travel back and forth as transferables (the worker only
// sends a frame when the page has given a buffer set back: that is the back-pressure). The worker trusts no
// page message: it checks every field (src/host/messageCheck.ts) before acting, and answers a bad one with a
// non-fatal `error` naming the message type and the field, its state as it was.

import type { Balance } from '../control/balance.ts';
import type { MotionSamples } from '../model/motion/samples.ts';
import type { MuscleModelName } from '../model/muscle/choice.ts';
import type { AnyModel, Model, MuscleClass } from '../model/schema.ts';
import type { PelvisMode } from '../sim/world.ts';

// Type-only imports: importing the protocol pulls none of the simulation's code into the page.
export type { PelvisMode };

import type { Preset } from '../model/preset.ts';

export { BALANCES, type Balance, DEFAULT_BALANCE } from '../control/balance.ts';
export { MUSCLE_MODELS, type MuscleModelName } from '../model/muscle/choice.ts';
export { PRESETS, type Preset } from '../model/preset.ts';
export const PELVIS_MODES: readonly PelvisMode[] = ['fixed', 'free'];
/**
 * The ragdoll's feet: 'hinge' (the foot one body on the ankle alone, gait2392's subtalar and mtp held at 0; the
 * default) or 'subtalar' (each talus a body between the ankle and gait2392's subtalar hinge:
 * SimulationOptions.subtalar), on which the COM can roll over one foot (single-leg stance).
 */
export const FEET = ['hinge', 'subtalar'] as const;
export { MAX_STRIDE } from '../model/ragdoll/standing.ts';
export type Feet = (typeof FEET)[number];

/** What decides the motion besides the excitations (changing it rebuilds the simulation at t = 0). */
export interface SimConfig {
  readonly pelvis: PelvisMode;
  readonly preset: Preset;
  readonly activationDynamics: boolean;
  /**
   * The muscles' model: 'thelen' (the model's own), 'millard' (init.millardModel's muscles) or 'degroote' (the
   * Thelen muscles converted as OpenSim's replaceMuscles converts them).
   */
  readonly muscleModel: MuscleModelName;
  /** The ragdoll's feet (FEET); subtalar_angle_r/l are coordinates of the run on 'subtalar' feet. */
  readonly feet: Feet;
  /**
   * With the pelvis free, how far the right foot starts ahead of the left (m, heel to heel; negative: the left
   * ahead; within MAX_STRIDE): SimulationOptions.stride. Absent: 0, side by side.
   */
  readonly stride?: number;
  /** With the pelvis free, the standing controller (BALANCES). Absent: DEFAULT_BALANCE. */
  readonly balance?: Balance;
}

/**
 * A layout's config: the run's, or a loaded model's, whose muscleModel is its muscles' one class (`schutte`,
 * `rigidTendon`: a model file's Schutte1993Muscle_Deprecated or RigidTendonMuscle, no choice for gait2392), or
 * 'mixed' when they mix classes (each
 * muscle runs as its own; ModelInfo.muscleClasses lists them, as the page's status line).
 */
export interface LayoutConfig extends Omit<SimConfig, 'muscleModel' | 'feet' | 'stride' | 'balance'> {
  readonly muscleModel: MuscleModelName | 'schutte' | 'rigidTendon' | 'mixed';
  /** The ragdoll's feet and its stride; a loaded model has its own feet, so none. */
  readonly feet?: Feet;
  readonly stride?: number;
}

/** Everything a run needs: config, excitations at t = 0, and where to stop (null: run on). */
export interface RunSpec {
  readonly config: SimConfig;
  /** Muscle name -> excitation 0..1; muscles not named are at 0. */
  readonly excitations: Readonly<Record<string, number>>;
  /** Pause once this many steps have run from t = 0 (null: never). */
  readonly stopAt: number | null;
  /**
   * Pose control: when not null (and the pelvis is fixed) the pose controller sets the excitations, towards
   * these targets (coordinate -> rad within its range, OpenSim names and signs; the rest held where they
   * start). Absent or null: the excitations above drive the muscles.
   */
  readonly targets?: Readonly<Record<string, number>> | null;
  /** Pushes, each applied when the run reaches its step (a link replays the pushes it was given). */
  readonly pushes?: readonly Push[];
}

/**
 * What one push may be, wherever it comes from (page, link, CLI): its largest force component (N, about 100 times
 * the body's weight), its longest duration (s), and how many pushes one run holds.
 */
export const MAX_PUSH_FORCE = 1e5;
export const MAX_PUSH_DURATION = 10;
export const MAX_PUSHES = 1000;

/** A push on a body: a force (N, in ground: x forward, y up, z to the body's right at t = 0) for a while. */
export interface Push {
  /** The step (since t = 0) before which the push starts. */
  readonly step: number;
  /** A ragdoll body (e.g. 'pelvis'). */
  readonly body: string;
  readonly force: readonly [number, number, number];
  /** s. */
  readonly duration: number;
}

/** A contact/visual shape in its body's frame (m). */
export type SegmentShape =
  | {
      readonly kind: 'capsule';
      readonly from: readonly [number, number, number];
      readonly to: readonly [number, number, number];
      readonly radius: number;
    }
  | {
      readonly kind: 'box';
      readonly center: readonly [number, number, number];
      readonly halfExtents: readonly [number, number, number];
    }
  | { readonly kind: 'ball'; readonly center: readonly [number, number, number]; readonly radius: number };

/** Sizes and names of everything in a frame; sent once per (re)build. */
export interface SimLayout {
  /** Physics step, s. */
  readonly dt: number;
  readonly config: LayoutConfig;
  /** Bodies in frame order, with the shapes that draw them. */
  readonly bodies: readonly { readonly name: string; readonly shapes: readonly SegmentShape[] }[];
  /** Muscles in frame order (the model's). */
  readonly muscles: readonly string[];
  /** Muscle m's path points occupy point slots first[m] .. first[m] + capacity[m] - 1. */
  readonly pointFirst: readonly number[];
  readonly pointCapacity: readonly number[];
  /** Coordinates in frame order (OpenSim names). */
  readonly coordinates: readonly string[];
  /** Ground plane height (m) in the free mode; null when the pelvis is fixed. */
  readonly groundHeight: number | null;
}

/** Floats per body in FrameBuffers.bodies: px, py, pz, qx, qy, qz, qw. */
export const BODY_STRIDE = 7;
/** Floats per muscle in FrameBuffers.muscles, at these offsets. */
export const MUSCLE_STRIDE = 5;
export const M_EXCITATION = 0;
export const M_ACTIVATION = 1;
/** Tendon force, N. */
export const M_FORCE = 2;
/** Fiber length, m. */
export const M_FIBER_LENGTH = 3;
/** Active path points this frame (a small whole number). */
export const M_POINT_COUNT = 4;

export interface FrameBuffers {
  readonly bodies: Float32Array<ArrayBuffer>;
  /** xyz per point slot, in ground (m). */
  readonly points: Float32Array<ArrayBuffer>;
  readonly muscles: Float32Array<ArrayBuffer>;
  /** Coordinates in layout order (rad, m): doubles, so readouts carry the simulation's exact values. */
  readonly coordinates: Float64Array<ArrayBuffer>;
  /**
   * What balancing stands on (BALANCE_STRIDE, in ground, m): the whole-body centre of mass, the centre of pressure
   * the standing controller asks for, its soles' corners and their shares of the weight (0 for a foot off the
   * support; all 0 and the centre of pressure NaN when no standing controller runs).
   */
  readonly balance: Float32Array<ArrayBuffer>;
}

/** Floats in FrameBuffers.balance, at these offsets: COM (3), centre of pressure (3), soles (2 x 4 x 3), shares (2). */
export const BALANCE_STRIDE = 32;
export const B_COM = 0;
export const B_COP = 3;
export const B_SOLES = 6;
export const B_SHARES = 30;

export function allocateFrame(layout: SimLayout): FrameBuffers {
  const slots = layout.pointCapacity.reduce((s, c) => s + c, 0);
  return {
    bodies: new Float32Array(BODY_STRIDE * layout.bodies.length),
    points: new Float32Array(3 * slots),
    muscles: new Float32Array(MUSCLE_STRIDE * layout.muscles.length),
    coordinates: new Float64Array(layout.coordinates.length),
    balance: new Float32Array(BALANCE_STRIDE),
  };
}

/** Whether a buffer set returned by the page still fits the layout (a rebuild may have changed it). */
export function fitsLayout(frame: FrameBuffers, layout: SimLayout): boolean {
  const fresh = allocateFrame(layout);
  return (
    frame.bodies.length === fresh.bodies.length &&
    frame.points.length === fresh.points.length &&
    frame.muscles.length === fresh.muscles.length &&
    frame.coordinates.length === fresh.coordinates.length &&
    frame.balance.length === fresh.balance.length
  );
}

export function frameTransferables(frame: FrameBuffers): ArrayBuffer[] {
  return [
    frame.bodies.buffer,
    frame.points.buffer,
    frame.muscles.buffer,
    frame.coordinates.buffer,
    frame.balance.buffer,
  ] as ArrayBuffer[];
}

/** Simulated seconds between two samples of the worker's recording of the run (the CLI's default --sample-dt). */
export const RECORDING_INTERVAL = 0.01;
/**
 * Most samples the recording keeps; past it the oldest go first. 5 minutes simulated at RECORDING_INTERVAL:
 * 337 doubles a sample for the ragdoll (30 coordinates, 92 muscles), so about 81 MB at the most, and as much
 * again for a moment while a `recording` answer is copied out (measured: 162 MB of array buffers, the copy 0.3 s).
 */
export const MAX_RECORDING_SAMPLES = 30_000;

/**
 * The run so far as the worker sampled it (src/host/recorder.ts): from t = 0 (or, past MAX_RECORDING_SAMPLES,
 * from the oldest sample kept) every RECORDING_INTERVAL of simulated time, and last the state when it was asked.
 */
export interface Recording extends MotionSamples {
  readonly config: SimConfig;
  /** s between samples (the last one may be closer). */
  readonly interval: number;
  /** Samples dropped from the start to stay within MAX_RECORDING_SAMPLES (0: the recording starts at t = 0). */
  readonly dropped: number;
  readonly time: Float64Array<ArrayBuffer>;
  readonly values: Float64Array<ArrayBuffer>;
  readonly speeds: Float64Array<ArrayBuffer>;
  readonly activations: Float64Array<ArrayBuffer>;
  readonly fiberLengths: Float64Array<ArrayBuffer>;
  readonly forces: Float64Array<ArrayBuffer>;
}

export function recordingTransferables(r: Recording): ArrayBuffer[] {
  return [
    r.time.buffer,
    r.values.buffer,
    r.speeds.buffer,
    r.activations.buffer,
    r.fiberLengths.buffer,
    r.forces.buffer,
  ];
}

/** Page -> worker. Each message is checked whole before it acts: a refused one changes nothing. */
export type ToWorker =
  /** Build the simulation; the worker answers `ready` then frames. */
  | {
      readonly type: 'init';
      readonly model: Model;
      /**
       * gait2392 with Millard2012EquilibriumMuscles (public/muscles-millard.json): the same bodies and paths as
       * `model`; needed by runs with the 'millard' muscle model. Absent or null: those runs are refused.
       */
      readonly millardModel?: AnyModel | null;
      readonly run: RunSpec;
      readonly paused: boolean;
      readonly speed: number;
    }
  /** Every muscle's excitation (unnamed ones 0), applied at the next step boundary. */
  | { readonly type: 'setExcitations'; readonly excitations: Readonly<Record<string, number>> }
  /** Pose control targets (coordinate -> rad), merged into the ones set; turns pose control on. */
  | { readonly type: 'setTargets'; readonly targets: Readonly<Record<string, number>> }
  /** Pose control on (targets kept, or none: hold the pose) or off (the excitations stay where it left them). */
  | { readonly type: 'poseControl'; readonly enabled: boolean }
  /**
   * Rebuild from t = 0 with this run (new config, excitations and stop step). A run with a stop step runs to it
   * (as a link with `steps=` does), whether paused before or not; without one, paused stays as it was.
   */
  | { readonly type: 'restart'; readonly run: RunSpec }
  /**
   * Push a body from the next step on (the pelvis only when it is free); the worker answers `pushed` with the
   * step, so a link can hold the push.
   */
  | {
      readonly type: 'push';
      readonly body: string;
      readonly force: readonly [number, number, number];
      readonly duration: number;
    }
  /** Pause, or run on (which also drops the run's stop step). */
  | { readonly type: 'pause'; readonly paused: boolean }
  /** Pause, then run exactly `count` steps (a whole number up to messageCheck.ts's MAX_STEP_COUNT) and send the frame. */
  | { readonly type: 'step'; readonly count: number }
  /** Simulated seconds per wall second (within messageCheck.ts's SPEED_RANGE). */
  | { readonly type: 'speed'; readonly speed: number }
  /** A frame's buffers, given back for reuse. */
  | { readonly type: 'release'; readonly frame: FrameBuffers }
  /** Send the run so far (the worker answers `recording` with the same id). */
  | { readonly type: 'recording'; readonly id: number }
  /**
   * Open a motion: an OpenSim .mot or .sto file's text (at most MAX_MOTION_CHARS) and its file name (its
   * extension decides an old header's unit). The worker answers `motion` and plays it from its start, the
   * simulation held where it is; a file it cannot read is refused (`error`, request 'motion') and nothing changes.
   */
  | { readonly type: 'motion'; readonly text: string; readonly name: string }
  /** Playback of the open motion: play or pause, seek to a time of the file (s), speed (SPEED_RANGE), loop. */
  | {
      readonly type: 'playback';
      readonly playing?: boolean;
      readonly time?: number;
      readonly speed?: number;
      readonly loop?: boolean;
    }
  /** Close the motion: the simulation runs on from where it was held. */
  | { readonly type: 'closeMotion' }
  /**
   * Open an OpenSim model: its .osim text (at most MAX_MODEL_CHARS) and file name, simulated body for body
   * (ModelSimulation) with these excitations and controls from t = 0, its root held when `pelvis` is fixed and it floats. The
   * worker answers `model` then `ready` with the model's layout; the ragdoll is held meanwhile. A model it cannot
   * read or simulate is refused (`error`, request 'openModel', the reader's reason naming the element) and what
   * ran runs on. While a model is open, setExcitations, restart, pause, step and speed act on it; pose control,
   * pushes, recordings and motions are refused.
   */
  | {
      readonly type: 'openModel';
      readonly text: string;
      readonly name: string;
      readonly pelvis: PelvisMode;
      readonly excitations: Readonly<Record<string, number>>;
      /**
       * Its actuators' controls (CoordinateActuators' and body actuators') from t = 0 (multiples of each one's optimal force, held within its
       * control bounds), as setControls sets them; names the model lacks are said when it opens and dropped.
       */
      readonly controls: Readonly<Record<string, number>>;
      /** Pause once this many of the model's steps have run from t = 0, running until then (null: never). */
      readonly stopAt: number | null;
      /**
       * The files of its ContactMeshes the page has (src/model/mesh/contactMesh.ts contactMeshFiles), by base name
       * in lower case, at most MAX_CONTACT_MESH_BYTES in all; absent: none. A mesh an ElasticFoundationForce uses
       * and not given here refuses the model, naming the ContactMesh and its file.
       */
      readonly contactMeshes?: Readonly<Record<string, Uint8Array>>;
    }
  /**
   * A loaded model's actuators' controls (CoordinateActuators' and body actuators'; multiples of each one's optimal force; unnamed ones 0), held
   * within each one's control bounds; refused when no model is open.
   */
  | { readonly type: 'setControls'; readonly controls: Readonly<Record<string, number>> }
  /** Close the open model: the ragdoll runs on from where it was held (the worker answers `model` null, `ready`). */
  | { readonly type: 'closeModel' };

/** Worker -> page. */
export type FromWorker =
  | { readonly type: 'ready'; readonly layout: SimLayout }
  /** A push message was applied: from this step on (the run's pushes now hold it). */
  | { readonly type: 'pushed'; readonly push: Push }
  /** The controller cannot do what the targets ask (e.g. a lift it cannot balance), or can again (null). */
  | { readonly type: 'notice'; readonly message: string | null }
  /** The answer to a `recording` request (its id): the run so far. */
  | { readonly type: 'recording'; readonly id: number; readonly recording: Recording }
  | {
      readonly type: 'frame';
      /** Steps since t = 0. */
      readonly step: number;
      /** Simulated time, s. */
      readonly time: number;
      readonly paused: boolean;
      readonly frame: FrameBuffers;
      /** While a motion is open: the frame shows it at this time of the file (s), playing or paused. */
      readonly playback?: { readonly time: number; readonly playing: boolean } | null;
    }
  /** A motion was opened (the answer to `motion`): what is played from it and how. */
  | { readonly type: 'motion'; readonly motion: MotionInfo }
  /** A model was opened (the answer to `openModel`, its `ready` follows), or closed (null). */
  | { readonly type: 'model'; readonly model: ModelInfo | null }
  /**
   * The open model's simulation cannot go on from its state (it diverged: a body's pose or velocity not finite,
   * or a body turning faster than any body's motion; ModelSimulation's SimulationDiverged): the worker has paused
   * it where it was, and it stays open; `message` says when and which body.
   */
  | { readonly type: 'diverged'; readonly message: string }
  /** The worker stopped for good (the build failed, a step threw): nothing more comes from it. */
  | { readonly type: 'error'; readonly fatal: true; readonly message: string; readonly stack: string }
  /**
   * One page message refused before anything was done with it (a field of the wrong type, out of its range,
   * naming no muscle or coordinate, or a message that needs `init` first): the worker runs on, its state as
   * it was. `message` reads "<request>.<field>: <what was wrong>".
   */
  | {
      readonly type: 'error';
      readonly fatal: false;
      readonly message: string;
      /** The refused message's type; null when it had none (not an object, no string `type`, unreadable). */
      readonly request: string | null;
      /** Path of the bad field in the message, e.g. 'targets.knee_angle_r' ('' for the message as a whole). */
      readonly field: string;
    };

/** Longest motion file text a `motion` message may carry (characters; the walking trial is 1 MB). */
export const MAX_MOTION_CHARS = 32_000_000;

/** Longest .osim text an `openModel` message may carry (characters; gait2392 is 1.1 MB). */
export const MAX_MODEL_CHARS = 64_000_000;

/** Most bytes of contact mesh files an `openModel` message may carry (opensim-core's sphere.obj is 42 kB). */
export const MAX_CONTACT_MESH_BYTES = 64_000_000;

/** A model opened in the worker, as the page shows it (src/host/modelMode.ts modelInfo). */
export interface ModelInfo {
  /** The file's name, as the page gave it. */
  readonly name: string;
  /** In frame order: OpenSim name, label, side (from its name or the joints it crosses; null: none) and joints. */
  readonly muscles: readonly {
    readonly name: string;
    readonly label: string;
    readonly side: 'r' | 'l' | null;
    /** The joints with coordinates between the bodies of its path points, in the model's joint order. */
    readonly joints: readonly string[];
    /** m: the plots give its fiber length in optimal fiber lengths. */
    readonly optimalFiberLength: number;
  }[];
  readonly coordinates: readonly {
    readonly name: string;
    readonly joint: string;
    readonly motionType: 'rotational' | 'translational';
    /** rad or m. */
    readonly range: readonly [number, number];
    readonly locked: boolean;
    /** A CoordinateCouplerConstraint's dependent coordinate: it follows its independent one. */
    readonly dependent: boolean;
  }[];
  /** Every body's mass properties (kg, m, kg m^2 about the centre of mass: Ixx, Iyy, Izz, Ixy, Ixz, Iyz). */
  readonly bodies: readonly {
    readonly name: string;
    readonly mass: number;
    readonly massCenter: readonly [number, number, number];
    readonly inertia: readonly number[];
  }[];
  /**
   * Its CoordinateActuators, each driving its coordinate with optimalForce * control (N m, or N on a slider), then
   * its body actuators (PointActuator, PointToPointActuator, PistonActuator: N on their bodies; TorqueActuator: N m).
   */
  readonly actuators: readonly {
    readonly name: string;
    /** A CoordinateActuator's coordinate ('' for a body actuator). */
    readonly coordinate: string;
    /** A body actuator's OpenSim class, bodies and unit (absent for a CoordinateActuator). */
    readonly onBodies?: {
      readonly className: string;
      readonly bodies: readonly string[];
      /** N m for a TorqueActuator, N/m for a ControllableSpring (its control is a stiffness). */
      readonly unit: 'N' | 'N m' | 'N/m';
    };
    readonly optimalForce: number;
    /** Control bounds (null: unbounded). */
    readonly minControl: number | null;
    readonly maxControl: number | null;
  }[];
  /**
   * The muscles' OpenSim classes with how many muscles of each, in order of first use (a model may mix them:
   * each muscle runs as its own class).
   */
  readonly muscleClasses: readonly { readonly name: MuscleClass; readonly count: number }[];
  /**
   * The contact geometry its forces use that a body carries (ContactSpheres, and ContactMeshes by their files;
   * half-spaces and what stands on ground are left out: the floor is drawn), drawn with its bodies.
   */
  readonly contactShapes: readonly ContactShape[];
  /** Whether its root joint lets it float (a FreeJoint, a CustomJoint with six coordinates). */
  readonly floats: boolean;
  /** The pelvis mode applied (null: the root does not float and is simulated as the file says). */
  readonly pelvis: PelvisMode | null;
  /** Things taken other than as asked, one line each. */
  readonly warnings: readonly string[];
}

/** A ContactSphere or ContactMesh on a body, on its frame (location m, body-fixed XYZ orientation rad). */
export type ContactShape = {
  readonly name: string;
  readonly body: string;
  readonly location: readonly [number, number, number];
  readonly orientation: readonly [number, number, number];
} & ({ readonly kind: 'sphere'; readonly radius: number } | { readonly kind: 'mesh'; readonly file: string });

/** An opened motion as the page shows it. */
export interface MotionInfo {
  /** The file's name, as the page gave it. */
  readonly name: string;
  /** First and last time of the file, s. */
  readonly start: number;
  readonly end: number;
  readonly rows: number;
  /** Rotations in degrees, and whether the header said so or the file's kind did (an old .mot: degrees). */
  readonly inDegrees: boolean;
  readonly degreesFrom: 'header' | 'default';
  /** Coordinates played (the ragdoll's, OpenSim names). */
  readonly played: readonly string[];
  /** The file's model coordinates the ragdoll does not have: not played. */
  readonly lacking: readonly string[];
  /** The ragdoll's model coordinates the file lacks: held at their defaults. */
  readonly missing: readonly string[];
  /** Columns that drive nothing (speeds, markers, forces, ...): how many, and the first few. */
  readonly unused: number;
  readonly unusedSample: readonly string[];
  /** 'file': the muscles take the file's activations (the rest the excitations); 'excitations': the excitations. */
  readonly activations: 'file' | 'excitations';
  /** Things taken other than as written, one line each. */
  readonly warnings: readonly string[];
}

/** What an end must be able to do to send: a Worker on the page, the worker's global scope inside. */
export interface MessageTarget {
  postMessage(message: unknown, transfer: Transferable[]): void;
}

/** Transferables of a message: a frame's buffers, a recording's arrays, nothing else. */
export function transferablesOf(message: ToWorker | FromWorker): ArrayBuffer[] {
  if (message.type === 'frame' || message.type === 'release') return frameTransferables(message.frame);
  if (message.type === 'recording' && 'recording' in message)
    return recordingTransferables(message.recording);
  return [];
}

export function postToWorker(worker: MessageTarget, message: ToWorker): void {
  worker.postMessage(message, transferablesOf(message));
}

export function postToPage(scope: MessageTarget, message: FromWorker): void {
  scope.postMessage(message, transferablesOf(message));
}

/** For the `never` check at the end of each dispatch. */
export function unhandled(message: never): never {
  throw new Error(`unhandled message ${JSON.stringify(message)}`);
}
