// What both plants of a loaded model share (ModelSimulation, ReducedSimulation): the model's muscles as OpenSim
// runs them (the opensim preset's rules, activation dynamics, each muscle its own class), their readouts, the
// excitations and controls set by name (modelInputs.ts), and the fixed step's count.
import type { Readout } from '../model/kinematics/layout.ts';
import { MuscleSet } from '../model/muscle/muscleSet.ts';
import { presetRules } from '../model/preset.ts';
import type { AnyModel, AnyMuscle } from '../model/schema.ts';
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
