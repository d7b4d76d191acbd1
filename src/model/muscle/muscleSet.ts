// Every muscle of the model in the physics loop: activation and fiber advanced by the model core's implicit
// step at the MTU lengths the paths give (src/model/ragdoll/muscleGeometry.ts), and the tendon tension that
// the paths put back on the bodies. Thelen2003Muscles alone run the Thelen step under the preset's constants
// and rules; muscles of any other class (options.muscles, or a model file's own, each muscle its own class) run
// their own MuscleModel (model.ts), as OpenSim 4.6 runs them, whatever the preset (a Thelen muscle among them
// by ThelenModel, OpenSim's plain rules).

import type { Preset } from '../preset.ts';
import {
  type AnyModel,
  type AnyMuscle,
  type MuscleClass,
  muscleClassOf,
  type ThelenMuscle,
} from '../schema.ts';
import { type MuscleModelName, muscleModelOf } from './choice.ts';
import {
  createMuscleModel,
  createMuscleModelOutput,
  type MuscleModel,
  type MuscleModelOutput,
  type MuscleModelState,
} from './model.ts';
import { type MuscleParams, muscleParams } from './params.ts';
import { cosPennation } from './pennation.ts';
import type { MuscleRules } from './rules.ts';
import { createMuscleState, type MuscleState, type StepOptions, stepMuscle } from './step.ts';
import { TendonTable } from './tendonTable.ts';
import { createMuscleOutput, type MuscleOutput } from './thelen.ts';

/**
 * m/s: speedSlopes' central-difference step (about 2e-4 of gait models' v_max L_opt, 10 L_opt/s; the curves are
 * smooth there).
 */
const SLOPE_STEP = 1e-4;

export interface MuscleSetOptions {
  readonly preset: Preset;
  readonly rules: MuscleRules;
  readonly activationDynamics: boolean;
  /** Implicit fiber sub-steps per fiber step. */
  readonly substeps: number;
  /**
   * Physics steps per fiber (and activation) step, >= 1. The muscles take turns: each physics step advances
   * the fibers of about 1/fiberInterval of them by fiberInterval steps' time; in between, every muscle's
   * tension follows its MTU length through the tendon with the fiber held (the tendon is the stiff element that
   * couples the muscle to the bodies, so it is updated every step; the fiber's implicit step is stable at any
   * step length and costs several times the tendon's).
   */
  readonly fiberInterval: number;
  /**
   * The muscles to run, by class and properties, in model.muscles' order (same names): e.g. the Millard model
   * file's, or replaceMusclesWithDeGroote's (choice.ts musclesFor). Default: model.muscles. Each muscle its
   * own class; all Thelen2003Muscles run under the preset and `rules`, any other mix ignores both.
   */
  readonly muscles?: readonly AnyMuscle[];
}

export class MuscleSet {
  readonly names: readonly string[];
  /**
   * The muscle model that runs (the class of every muscle), or null where the muscles' classes differ or their
   * one class is no muscle model of the choice (a model file's Schutte1993Muscle_Deprecated).
   */
  readonly muscleModel: MuscleModelName | null;
  /**
   * Thelen2003Muscle parameters of model.muscles under the preset: what the Thelen step runs (and, whatever the
   * muscle model, what the pose controller's statics assume today). Null where model.muscles are not all
   * Thelen2003Muscles (a model file of other classes: only their own models run).
   */
  readonly params: readonly MuscleParams[] | null;
  readonly excitations: Float64Array;
  readonly activations: Float64Array;
  readonly fiberLengths: Float64Array;
  readonly tensions: Float64Array;
  /** d(tension)/d(MTU length) of the last step, N/m (the fiber's implicit response included). */
  readonly stiffness: Float64Array;
  private readonly states: MuscleState[];
  /** Per muscle: the physics step its fiber was last advanced to, and L_CE cos(pennation) there. */
  private readonly advancedAt: Int32Array;
  private readonly alongTendon: Float64Array;
  /** The held tendons of the Thelen step (null where the muscle models run). */
  private readonly tendons: TendonTable | null;
  private stepIndex = 0;
  private readonly output: MuscleOutput = createMuscleOutput();
  private readonly stepOptions: StepOptions;
  /** Millard or De Groote: one model per muscle (null: the Thelen step above runs, with `params`). */
  readonly models: readonly MuscleModel[] | null;
  private readonly modelStates: MuscleModelState[] = [];
  private readonly modelOutput: MuscleModelOutput = createMuscleModelOutput();
  /** speedSlopes' evaluations (not modelOutput, which holds the step's). */
  private readonly scratchOutput: MuscleModelOutput = createMuscleModelOutput();

  constructor(
    model: AnyModel,
    private readonly options: MuscleSetOptions,
  ) {
    this.names = model.muscles.map((m) => m.name);
    const given = options.muscles ?? model.muscles;
    const muscleClass = classOfAll(given, this.names);
    this.muscleModel = muscleClass === null ? null : muscleModelOf(muscleClass);
    const thelen = muscleClass === 'Thelen2003Muscle';
    this.models = thelen ? null : given.map((m) => createMuscleModel(m));
    const own = thelen ? given : model.muscles;
    this.params = own.every(isThelen) ? own.map((m) => muscleParams(m, options.preset)) : null;
    const n = this.names.length;
    this.excitations = new Float64Array(n);
    this.activations = new Float64Array(n);
    this.fiberLengths = new Float64Array(n);
    this.tensions = new Float64Array(n);
    this.stiffness = new Float64Array(n);
    this.states = [];
    this.advancedAt = new Int32Array(n);
    this.alongTendon = new Float64Array(n);
    this.tendons = thelen ? new TendonTable(this.params!, options.rules) : null;
    this.stepOptions = {
      rules: options.rules,
      activationDynamics: options.activationDynamics,
      substeps: options.substeps,
    };
  }

  /**
   * Fibers at static equilibrium at the MTU lengths (m, per muscle) and activations equal to the excitations
   * (as OpenSim's equilibrateMuscles after setting the activations), tensions at that state.
   */
  equilibrate(lengths: Float64Array): void {
    if (this.models) {
      this.equilibrateModels(this.models, lengths);
      return;
    }
    this.states.length = 0;
    this.stepIndex = 0;
    this.advancedAt.fill(0);
    const params = this.params!;
    for (let m = 0; m < this.names.length; m++) {
      const p = params[m]!;
      const s = createMuscleState(p, this.excitations[m]!, lengths[m]!, 'equilibrium', this.options.rules);
      this.states.push(s);
      // A zero-length step evaluates the state without moving it.
      stepMuscle(p, s, this.excitations[m]!, lengths[m]!, 0, this.stepOptions, this.output);
      this.record(m, s);
    }
  }

  private record(m: number, s: MuscleState): void {
    this.activations[m] = s.activation;
    this.fiberLengths[m] = s.fiberLength;
    this.tensions[m] = this.output.tendonForce;
    this.stiffness[m] = this.output.stepStiffness;
    this.alongTendon[m] = s.fiberLength * cosPennation(this.params![m]!, s.fiberLength);
  }

  /**
   * Advances every muscle over dt at the MTU lengths (m, per muscle): the fibers whose turn it is by their
   * implicit step, the others' tendons with the fiber held.
   */
  step(lengths: Float64Array, dt: number): void {
    if (this.models) {
      this.stepModels(this.models, lengths, dt);
      return;
    }
    const out = this.output;
    const params = this.params!;
    const k = this.options.fiberInterval;
    const now = ++this.stepIndex;
    // The fibers whose turn it is: (now + m) a multiple of k.
    const first = (k - (now % k)) % k;
    for (let m = first; m < this.states.length; m += k) {
      const s = this.states[m]!;
      stepMuscle(
        params[m]!,
        s,
        this.excitations[m]!,
        lengths[m]!,
        (now - this.advancedAt[m]!) * dt,
        this.stepOptions,
        out,
      );
      this.advancedAt[m] = now;
      this.record(m, s);
    }
    // The others' fibers held: their tendons take the MTU's length change.
    this.tendons!.held(lengths, this.alongTendon, this.tensions, first, k);
  }

  /**
   * Per muscle whose tension reads its MTU's lengthening speed (a rigid tendon's: Millard, De Groote,
   * RigidTendonMuscle), d(tension)/d(speed) at its last step's state, activation and length, about `speeds`
   * (m/s: the speed that step read), by a central difference of evaluate (N s/m); 0 for the others (a compliant
   * tendon's tension follows its fiber state and length only). For the model simulation's implicit damping.
   */
  speedSlopes(lengths: Float64Array, speeds: Float64Array, out: Float64Array): void {
    out.fill(0);
    const models = this.models;
    if (models === null) return;
    const o = this.scratchOutput;
    for (let m = 0; m < models.length; m++) {
      const model = models[m]!;
      if (!model.rigidTendon) continue;
      const s = this.modelStates[m]!;
      const v = speeds[m]!;
      const h = SLOPE_STEP;
      const up = model.evaluate(s.activation, s.fiber, lengths[m]!, v + h, o).tendonForce;
      const down = model.evaluate(s.activation, s.fiber, lengths[m]!, v - h, o).tendonForce;
      out[m] = (up - down) / (2 * h);
    }
  }

  /** State for hashing: activation and fiber state (length, or De Groote's tendon force) of every muscle. */
  stateValues(): Float64Array {
    if (this.models) {
      const out = new Float64Array(2 * this.modelStates.length);
      this.modelStates.forEach((s, m) => {
        out[2 * m] = s.activation;
        out[2 * m + 1] = s.fiber;
      });
      return out;
    }
    const out = new Float64Array(2 * this.states.length);
    this.states.forEach((s, m) => {
      out[2 * m] = s.activation;
      out[2 * m + 1] = s.fiberLength;
    });
    return out;
  }

  private equilibrateModels(models: readonly MuscleModel[], lengths: Float64Array): void {
    this.modelStates.length = 0;
    this.stepIndex = 0;
    this.advancedAt.fill(0);
    for (let m = 0; m < models.length; m++) {
      const model = models[m]!;
      const e = this.excitations[m]!;
      const u = Math.min(Math.max(e, model.minControl), model.maxControl);
      const s = model.createState(u, lengths[m]!);
      this.modelStates.push(s);
      // A zero-length step evaluates the state without moving it.
      model.step(s, u, lengths[m]!, 0, this.modelOutput);
      this.recordModel(m, lengths[m]!);
    }
  }

  private recordModel(m: number, length: number): void {
    const out = this.modelOutput;
    this.activations[m] = out.activation;
    this.fiberLengths[m] = out.fiberLength;
    this.tensions[m] = out.tendonForce;
    this.stiffness[m] = out.stepStiffness;
    this.alongTendon[m] = length - out.tendonLength;
  }

  /** step() for Millard and De Groote muscles: the same turns, each model's own step and tendon. */
  private stepModels(models: readonly MuscleModel[], lengths: Float64Array, dt: number): void {
    const k = this.options.fiberInterval;
    const now = ++this.stepIndex;
    const first = (k - (now % k)) % k;
    const dynamics = this.options.activationDynamics;
    const n = models.length;
    let phase = (((0 - first) % k) + k) % k;
    for (let m = 0; m < n; m++) {
      const turn = phase === 0;
      phase = phase + 1 === k ? 0 : phase + 1;
      const model = models[m]!;
      const length = lengths[m]!;
      if (turn) {
        const s = this.modelStates[m]!;
        // Within the muscle's control bounds: De Groote has no minimum activation, and at activation 0 its
        // fiber velocity is infinite (OpenSim 4.6's own integrator then fails at t = 0).
        const e = this.excitations[m]!;
        const u = Math.min(Math.max(e, model.minControl), model.maxControl);
        // Without activation dynamics the activation is the excitation (the step's law then leaves it there).
        if (!dynamics) s.activation = u;
        model.step(s, u, length, (now - this.advancedAt[m]!) * dt, this.modelOutput);
        this.advancedAt[m] = now;
        this.recordModel(m, length);
      } else if (!model.rigidTendon) {
        // The fiber held: its tendon takes the MTU's length change (a rigid tendon's force stays).
        this.tensions[m] = model.heldTendonForce(length, this.alongTendon[m]!);
      }
    }
  }
}

/** The one class of every muscle, or null where they differ; throws naming the first muscle out of place. */
function classOfAll(muscles: readonly AnyMuscle[], names: readonly string[]): MuscleClass | null {
  if (muscles.length !== names.length) {
    throw new Error(`muscles: ${muscles.length} given for the model's ${names.length}`);
  }
  muscles.forEach((m, i) => {
    if (m.name !== names[i]) throw new Error(`muscles[${i}] (${m.name}): expected ${names[i]} in this place`);
  });
  const c = muscleClassOf(muscles[0]!);
  return muscles.every((m) => muscleClassOf(m) === c) ? c : null;
}

function isThelen(m: AnyMuscle): m is ThelenMuscle {
  return muscleClassOf(m) === 'Thelen2003Muscle';
}
