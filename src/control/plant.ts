// The plant: what a controller sees of the body it drives and the only way it acts on it. The controllers own
// this interface and the Simulation (src/sim/simulation.ts) satisfies it, so control depends on no engine:
// a test plant, a recorded one or another engine can stand in. Every array reader fills the caller's `out`
// (Float64Array for computing, Float32Array for display) and allocates nothing then.
import type { Readout } from '../model/kinematics/layout.ts';
import type { MuscleModel } from '../model/muscle/model.ts';
import type { MuscleParams } from '../model/muscle/params.ts';
import type { MuscleRules } from '../model/muscle/rules.ts';
import type { Preset } from '../model/preset.ts';
import type { ContactSet } from '../model/ragdoll/contacts.ts';
import type { MuscleGeometry } from '../model/ragdoll/muscleGeometry.ts';
import type { RagdollSpec } from '../model/ragdoll/spec.ts';

export interface Plant {
  /** The ragdoll's bodies, joints and masses (its preset's). */
  readonly spec: RagdollSpec;
  readonly preset: Preset;
  /** Gravity's magnitude, m/s^2, along the model's -y. */
  readonly gravity: number;
  /** The muscle rules the plant's muscles run by. */
  readonly rules: MuscleRules;
  readonly muscleNames: readonly string[];
  /** Every muscle's Thelen parameters, as the plant's Thelen muscle step uses them (muscleNames order). */
  readonly muscleParams: readonly MuscleParams[];
  /** The Millard or De Groote muscles that run instead, or null (Thelen's, by muscleParams). */
  readonly muscleModels: readonly MuscleModel[] | null;
  /** The ragdoll's coordinates (OpenSim names): the order of coordinates() and coordinateSpeeds(). */
  readonly coordinateNames: readonly string[];
  readonly bodyNames: readonly string[];
  /** 'fixed': the pelvis held in the air; 'free': the body on the ground. */
  readonly pelvis: 'fixed' | 'free';
  /** The physics step, s. */
  readonly dt: number;
  /** Simulated time, s, and physics steps taken. */
  readonly time: number;
  readonly steps: number;

  /** Coordinate values (rad; m for the pelvis translations), at the current state. */
  coordinates<T extends Readout>(out: T): T;
  /** Coordinate rates (rad/s; m/s), at the current state. */
  coordinateSpeeds<T extends Readout>(out: T): T;
  /** Body frame poses, 7 a body (position, quaternion x y z w), in ground. */
  bodyTransforms<T extends Readout>(out: T): T;
  /** Body frame origin velocities and angular velocities, 6 a body, in ground. */
  bodyVelocities<T extends Readout>(out: T): T;
  /** Activation, fiber length (m) and tendon force (N) per muscle, after the last step. */
  activations<T extends Readout>(out: T): T;
  fiberLengths<T extends Readout>(out: T): T;
  forces<T extends Readout>(out: T): T;
  /**
   * The muscles' geometry at the current state (MTU lengths, lengthening speeds, moment arms), the same object
   * whose lengths and wrenches the plant's muscles act through.
   */
  muscleGeometry(): MuscleGeometry;
  /** The whole body's centre of mass (3, m) and its velocity (3, m/s) in ground, at the current state. */
  centreOfMass<T extends Readout>(out: T): T;
  /** Ground contacts at the current state into `out`; returns how many there are in all. */
  contacts(out: ContactSet): number;

  /**
   * The fibers to static equilibrium at the current state with activations equal to the excitations: how a
   * controller that takes over at t = 0 starts the run from its own activations.
   */
  equilibrateMuscles(): void;
  /** Every muscle's excitation (muscleNames order), clamped to [0, 1]: the controller's only action. */
  setExcitationValues(values: ArrayLike<number>): void;
  /** Advances n physics steps. */
  step(n?: number): void;
}
