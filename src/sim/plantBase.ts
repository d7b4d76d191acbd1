// What both plants of a loaded model share (ModelSimulation, ReducedSimulation): the model's muscles as OpenSim
// runs them (the opensim preset's rules, activation dynamics, each muscle its own class), their readouts, the
// excitations and controls set by name (modelInputs.ts), and the fixed step's count.
import { type BodyActuatorOnBodies, bodyActuatorOnBodies } from '../model/force/bodyActuator.ts';
import { type BushingOnBodies, bushingOnBodies } from '../model/force/bushing.ts';
import { type PathForceLaw, pathForceLaw } from '../model/force/pathForce.ts';
import { type SpringOnBodies, springOnBodies } from '../model/force/pointToPointSpring.ts';
import { type PrescribedForceOnBody, prescribedForceOnBody } from '../model/force/prescribedForce.ts';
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

/** The model's force elements that act on bodies, on a plant's bodies. */
export interface BodyForces {
  readonly springs: readonly SpringOnBodies[];
  readonly bushings: readonly BushingOnBodies[];
  readonly bodyActuators: readonly BodyActuatorOnBodies[];
  readonly prescribed: readonly PrescribedForceOnBody[];
  /** The path forces' paths (null without any) and their tension laws. */
  readonly pathGeometry: MuscleGeometry | null;
  readonly pathLaws: readonly PathForceLaw[];
}

/**
 * The springs, bushings, body actuators, PrescribedForces and path forces of the model on a plant's bodies:
 * `bodyIndex(force, velocities)` gives a body's index (-1 the ground) for a force that reads the bodies'
 * velocities or not (the plant refuses a body whose velocity it does not have); the path forces' paths mounted as
 * the muscles' are.
 */
export function bodyForcesOf(
  model: AnyModel,
  bodyIndex: (force: string, velocities: boolean) => (body: string) => number,
  mounted: MountedBodies,
  warmStart: boolean,
): BodyForces {
  const pathForces = model.pathForces ?? [];
  return {
    springs: (model.springs ?? []).map((f) =>
      springOnBodies(f, bodyIndex(`PointToPointSpring ${f.name}`, false)),
    ),
    bushings: (model.bushings ?? []).map((f) =>
      bushingOnBodies(f, bodyIndex(`BushingForce ${f.name}`, true)),
    ),
    bodyActuators: (model.bodyActuators ?? []).map((a) =>
      bodyActuatorOnBodies(a, bodyIndex(`${bodyActuatorClass(a)} ${a.name}`, false)),
    ),
    prescribed: (model.prescribedForces ?? []).map((f) =>
      prescribedForceOnBody(f, bodyIndex(`PrescribedForce ${f.name}`, false)),
    ),
    // MuscleGeometry reads its muscles' names, paths and wraps alone, which a path force has.
    pathGeometry:
      pathForces.length === 0
        ? null
        : new MuscleGeometry({ ...model, muscles: pathForces } as unknown as Model, mounted, { warmStart }),
    pathLaws: pathForces.map(pathForceLaw),
  };
}
