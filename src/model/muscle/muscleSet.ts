// Every muscle of the model in the physics loop: activation and fiber advanced by the model core's implicit
// step at the MTU lengths the paths give (src/model/ragdoll/muscleGeometry.ts), and the tendon tension that
// the paths put back on the bodies.

import type { Preset } from '../preset.ts';
import type { Model } from '../schema.ts';
import { type MuscleParams, muscleParams } from './params.ts';
import { cosPennation } from './pennation.ts';
import type { MuscleRules } from './rules.ts';
import { createMuscleState, type MuscleState, type StepOptions, stepMuscle } from './step.ts';
import { TendonTable } from './tendonTable.ts';
import { createMuscleOutput, type MuscleOutput } from './thelen.ts';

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
}

export class MuscleSet {
  readonly names: readonly string[];
  readonly params: readonly MuscleParams[];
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
  private readonly tendons: TendonTable;
  private stepIndex = 0;
  private readonly output: MuscleOutput = createMuscleOutput();
  private readonly stepOptions: StepOptions;

  constructor(
    model: Model,
    private readonly options: MuscleSetOptions,
  ) {
    this.names = model.muscles.map((m) => m.name);
    this.params = model.muscles.map((m) => muscleParams(m, options.preset));
    const n = this.names.length;
    this.excitations = new Float64Array(n);
    this.activations = new Float64Array(n);
    this.fiberLengths = new Float64Array(n);
    this.tensions = new Float64Array(n);
    this.stiffness = new Float64Array(n);
    this.states = [];
    this.advancedAt = new Int32Array(n);
    this.alongTendon = new Float64Array(n);
    this.tendons = new TendonTable(this.params, options.rules);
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
    this.states.length = 0;
    this.stepIndex = 0;
    this.advancedAt.fill(0);
    for (let m = 0; m < this.names.length; m++) {
      const p = this.params[m]!;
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
    this.alongTendon[m] = s.fiberLength * cosPennation(this.params[m]!, s.fiberLength);
  }

  /**
   * Advances every muscle over dt at the MTU lengths (m, per muscle): the fibers whose turn it is by their
   * implicit step, the others' tendons with the fiber held.
   */
  step(lengths: Float64Array, dt: number): void {
    const out = this.output;
    const k = this.options.fiberInterval;
    const now = ++this.stepIndex;
    // The fibers whose turn it is: (now + m) a multiple of k.
    const first = (k - (now % k)) % k;
    for (let m = first; m < this.states.length; m += k) {
      const s = this.states[m]!;
      stepMuscle(
        this.params[m]!,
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
    this.tendons.held(lengths, this.alongTendon, this.tensions, first, k);
  }

  /** State for hashing: activation and fiber length of every muscle. */
  stateValues(): Float64Array {
    const out = new Float64Array(2 * this.states.length);
    this.states.forEach((s, m) => {
      out[2 * m] = s.activation;
      out[2 * m + 1] = s.fiberLength;
    });
    return out;
  }
}
