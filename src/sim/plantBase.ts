// What both plants of a loaded model share (ModelSimulation, ReducedSimulation): the model's muscles as OpenSim
// runs them (the opensim preset's rules, activation dynamics, each muscle its own class), their readouts, the
// excitations and controls set by name (modelInputs.ts), the fixed step's count, and the force elements on their
// bodies (PlantForces).
import {
  addBodyActuatorWrenches,
  type BodyActuatorOnBodies,
  bodyActuatorOnBodies,
} from '../model/force/bodyActuator.ts';
import { addBushingWrenches, type BushingOnBodies, bushingOnBodies } from '../model/force/bushing.ts';
import { type PathForceLaw, pathForceLaw, pathForceTension } from '../model/force/pathForce.ts';
import { addSpringWrenches, type SpringOnBodies, springOnBodies } from '../model/force/pointToPointSpring.ts';
import {
  addPrescribedWrenches,
  type PrescribedForceOnBody,
  prescribedForceOnBody,
} from '../model/force/prescribedForce.ts';
import type { Readout } from '../model/kinematics/layout.ts';
import { MuscleSet } from '../model/muscle/muscleSet.ts';
import { presetRules } from '../model/preset.ts';
import type { MountedBodies } from '../model/ragdoll/mount.ts';
import { MuscleGeometry } from '../model/ragdoll/muscleGeometry.ts';
import { type AnyModel, type AnyMuscle, bodyActuatorClass, type Model } from '../model/schema.ts';
import { ModelInputs } from './modelInputs.ts';

export abstract class PlantBase {
  readonly muscleNames: readonly string[];
  /** The model's CoordinateActuators, then its body actuators, each in its order. */
  readonly actuatorNames: readonly string[];
  /** Per actuator of actuatorNames: its control now. */
  readonly controls: Float64Array;
  abstract readonly dt: number;
  /** The muscles (null for a model without any: MuscleSet needs one). */
  protected readonly muscles: MuscleSet | null;
  /** The excitations and controls set by name. */
  protected readonly inputs: ModelInputs;
  protected stepCount = 0;

  constructor(
    model: AnyModel,
    options: { readonly muscles?: readonly AnyMuscle[]; readonly fiberInterval?: number },
  ) {
    this.muscles =
      model.muscles.length === 0
        ? null
        : new MuscleSet(model, {
            preset: 'opensim',
            rules: presetRules('opensim'),
            activationDynamics: true,
            substeps: 1,
            fiberInterval: Math.max(1, Math.floor(options.fiberInterval ?? 1)),
            muscles: options.muscles,
          });
    this.muscleNames = this.muscles?.names ?? [];
    this.inputs = new ModelInputs(model, this.muscles);
    this.actuatorNames = this.inputs.actuatorNames;
    this.controls = this.inputs.controls;
  }

  get time(): number {
    return this.stepCount * this.dt;
  }

  get steps(): number {
    return this.stepCount;
  }

  /** A muscle's excitation (held in [0, 1]) or an actuator's control (held in its bounds), by name. */
  setExcitation(name: string, value: number): void {
    this.inputs.set(name, value);
  }

  step(n = 1): void {
    for (let i = 0; i < n; i++) this.stepOnce();
  }

  protected abstract stepOnce(): void;

  /** Activation per muscle (muscleNames order), after the last step. */
  activations<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(this.muscleNames.length) as T);
    if (this.muscles !== null) target.set(this.muscles.activations);
    return target;
  }

  /** Tendon force per muscle, N, after the last step. */
  forces<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(this.muscleNames.length) as T);
    if (this.muscles !== null) target.set(this.muscles.tensions);
    return target;
  }

  /** Fiber length per muscle, m, after the last step. */
  fiberLengths<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(this.muscleNames.length) as T);
    if (this.muscles !== null) target.set(this.muscles.fiberLengths);
    return target;
  }
}

/**
 * The model's springs, bushings, body actuators, PrescribedForces and path forces on a plant's bodies, and what
 * they add to its step: `bodyIndex(force, velocities)` gives a body's index (-1 the ground) for a force that reads
 * the bodies' velocities or not (the plant refuses a body whose velocity it does not have); the path forces'
 * paths mounted as the muscles' are.
 */
export class PlantForces {
  readonly springs: readonly SpringOnBodies[];
  readonly bushings: readonly BushingOnBodies[];
  readonly bodyActuators: readonly BodyActuatorOnBodies[];
  readonly prescribed: readonly PrescribedForceOnBody[];
  /** The path forces' paths (null without any) and their tension laws. */
  readonly pathGeometry: MuscleGeometry | null;
  readonly pathLaws: readonly PathForceLaw[];
  /** Per path force: its tension at the last updateTensions (N). */
  readonly pathTensions: Float64Array;
  /** Per path force: its length at the last updateTensions or startPaths (m). */
  private readonly pathLast: Float64Array;

  constructor(
    model: AnyModel,
    bodyIndex: (force: string, velocities: boolean) => (body: string) => number,
    mounted: MountedBodies,
    warmStart: boolean,
  ) {
    const pathForces = model.pathForces ?? [];
    this.springs = (model.springs ?? []).map((f) =>
      springOnBodies(f, bodyIndex(`PointToPointSpring ${f.name}`, false)),
    );
    this.bushings = (model.bushings ?? []).map((f) =>
      bushingOnBodies(f, bodyIndex(`BushingForce ${f.name}`, true)),
    );
    this.bodyActuators = (model.bodyActuators ?? []).map((a) =>
      bodyActuatorOnBodies(a, bodyIndex(`${bodyActuatorClass(a)} ${a.name}`, false)),
    );
    this.prescribed = (model.prescribedForces ?? []).map((f) =>
      prescribedForceOnBody(f, bodyIndex(`PrescribedForce ${f.name}`, false)),
    );
    // MuscleGeometry reads its muscles' names, paths and wraps alone, which a path force has.
    this.pathGeometry =
      pathForces.length === 0
        ? null
        : new MuscleGeometry({ ...model, muscles: pathForces } as unknown as Model, mounted, { warmStart });
    this.pathLaws = pathForces.map(pathForceLaw);
    this.pathTensions = new Float64Array(pathForces.length);
    this.pathLast = new Float64Array(pathForces.length);
  }

  /** Whether addWrenches reads the bodies' velocities (a bushing's damping). */
  get readsVelocities(): boolean {
    return this.bushings.length > 0;
  }

  /** Takes the paths' lengths at these poses and coordinates as the last, so their first speeds are from here. */
  startPaths(poses: Float64Array, q: Float64Array): void {
    if (this.pathGeometry === null) return;
    this.pathGeometry.updateLengths(poses, q);
    this.pathLast.set(this.pathGeometry.lengths);
  }

  /**
   * Adds the springs', body actuators' (their controls at controls[first + k]), PrescribedForces' (at `time`) and
   * bushings' forces at (poses, velocities) into wrenches.
   */
  addWrenches(
    time: number,
    controls: Float64Array,
    first: number,
    poses: Float64Array,
    velocities: Float64Array,
    wrenches: Float64Array,
  ): void {
    for (const s of this.springs) addSpringWrenches(s, poses, wrenches);
    for (let k = 0; k < this.bodyActuators.length; k++)
      addBodyActuatorWrenches(this.bodyActuators[k]!, controls[first + k]!, poses, wrenches);
    for (const f of this.prescribed) addPrescribedWrenches(f, time, poses, wrenches);
    for (const b of this.bushings) addBushingWrenches(b, poses, velocities, wrenches);
  }

  /**
   * The path forces' tensions (pathTensions) at these poses and coordinates, each at its lengthening speed over
   * the last `dt` (as the limit forces' speed); returns their paths to apply them with, null without path forces.
   */
  updateTensions(poses: Float64Array, q: Float64Array, dt: number): MuscleGeometry | null {
    const g = this.pathGeometry;
    if (g === null) return null;
    g.updateLengths(poses, q);
    const lengths = g.lengths;
    for (let k = 0; k < this.pathLaws.length; k++) {
      const speed = (lengths[k]! - this.pathLast[k]!) / dt;
      this.pathLast[k] = lengths[k]!;
      this.pathTensions[k] = pathForceTension(this.pathLaws[k]!, lengths[k]!, speed);
    }
    return g;
  }
}
