// The pose controller: target joint angles in, muscle excitations out, every control tick. It owns nothing of
// the simulation; it reads its state and sets its excitations, so only the muscles move the body.
//
// Per tick: the ragdoll's statics at the current state (ragdollStatics.ts: coordinates, speeds, gravity hold
// torques, inertias, moment arms, MTU lengths and speeds); the demanded generalized force on every
// muscle-driven coordinate (jointFeedback.ts); each muscle's force as a linear function of its activation at
// its current fiber length and MTU speed (muscleForce.ts heldFiberForceAt); and the static optimisation
// (staticOptimization.ts) for the least sum of squared activations giving those forces. The activations are
// sent as the excitations. Coordinates without a target are held where they were at the first tick.

import { createMuscleModelOutput } from '../model/muscle/model.ts';
import type { MuscleParams } from '../model/muscle/params.ts';
import type { MuscleRules } from '../model/muscle/rules.ts';
import { poseCoordinates } from '../model/ragdoll/poseCoordinates.ts';
import type { Model } from '../model/schema.ts';
import { type Balance, DEFAULT_BALANCE } from './balance.ts';
import { DEFAULT_GAINS, type FeedbackGains, JointFeedback } from './jointFeedback.ts';
import {
  createLinearForces,
  type HeldMuscleStates,
  heldFiberForceAt,
  type LinearForces,
  modelForceAt,
} from './muscleForce.ts';
import type { Plant } from './plant.ts';
import { RagdollStatics } from './ragdollStatics.ts';
import { Stance } from './stance.ts';
import { DEFAULT_RHO, type StaticOptimizationResult, StaticOptimizer } from './staticOptimization.ts';
import { DEFAULT_WHOLE_BODY_GAINS, type WholeBodyGains, WholeBodyQP } from './wholeBody.ts';

/** Physics steps per control tick in step(): 4 ms at the default 2 ms step (measured as good as every step). */
export const DEFAULT_CONTROL_INTERVAL = 2;

/**
 * Physics steps per tick under the whole-body QP: 8 ms, within the muscles' activation lag (gait2392's
 * activation and deactivation time constants, 10 and 40 ms), measured as steady as a tick every 2 steps
 * (scripts/bench-stance.ts --balance qp --interval N: opensim's quiet drift 1.78 cm against 6.37) at half the
 * cost a second.
 */
export const QP_CONTROL_INTERVAL = 4;

/**
 * Active-set iterations one tick may spend (scripts/bench-control.ts: a warm tick takes 1-2, p99 12-20, a
 * working-set change up to ~50 at 10-35 us each). A tick that runs out sends its last iterate (within the
 * bounds, better than the last tick's) and the next tick goes on from it, so no tick's optimiser costs more
 * than ~0.5 ms.
 */
export const DEFAULT_TICK_ITERATIONS = 16;

/** Ticks at t = 0 with the fibers re-equilibrated after each (the excitations settle in 3: measured). */
const START_ITERATIONS = 4;

export interface PoseControllerOptions {
  /** The muscle rules the controller assumes (default: the plant's own, plant.rules). */
  readonly rules?: MuscleRules;
  /** Feedback gains (any subset; the rest from DEFAULT_GAINS). */
  readonly gains?: Partial<FeedbackGains>;
  /** Muscle force at the MTU's current speed (force-velocity; the default but under the whole-body QP) or isometric. */
  readonly forceVelocity?: boolean;
  /** Physics steps per tick in step() (default DEFAULT_CONTROL_INTERVAL; QP_CONTROL_INTERVAL under balance 'qp'). */
  readonly interval?: number;
  /** Active-set iterations per tick (default DEFAULT_TICK_ITERATIONS; Infinity: until converged). */
  readonly tickIterations?: number;
  /** With the pelvis free, how the body is balanced (balance.ts BALANCES; default DEFAULT_BALANCE). */
  readonly balance?: Balance;
  /** The whole-body QP's weights and gains (any subset; the rest from DEFAULT_WHOLE_BODY_GAINS). */
  readonly wholeBodyGains?: Partial<WholeBodyGains>;
}

export { BALANCES, type Balance } from './balance.ts';

/** Active-set iterations one whole-body QP tick may spend (124 unknowns, 33 rows; a warm tick takes a few). */
export const QP_TICK_ITERATIONS = 60;

/** m: under the whole-body QP a lift starts once the COM is this far inside the support sole (stance.ts liftMargin). */
export const QP_LIFT_MARGIN = 0.025;

/** s: under the whole-body QP a foot about to lift is unloaded over this long first. */
export const UNLOAD_TIME = 0.3;

/** rad/s: the joint feedback's frequency under the whole-body QP (DEFAULT_GAINS' 15 under the static optimisation). */
export const QP_JOINT_FREQUENCY = 10;

/**
 * The whole-body QP's own defaults (under balance 'qp', beneath the options the caller gives), with which it holds
 * every single-leg case of scripts/bench-stance.ts on subtalar feet, under tiny pelvis nudges too, and on one-axis
 * ankles its knees no longer sink in quiet standing (25-29 deg within 10-30 s with the force-velocity speeds;
 * 0.13-3.3 deg over the last second of 10 s without) and its lunge holds (22.6 / 26.3 deg off -> 0.77 / 1.10,
 * seed / opensim). Isometric muscle forces: the MTU speeds read
 * from the engine's body velocities were biased on one leg (the supporting medial gastrocnemius read 0.09-0.13
 * m/s lengthening while its length changed by 1e-4 m in 0.1 s, and its force-velocity factor put its planned
 * force at 1.47 times its tendon's), a steady model error the tasks settled on (the lifted hip 25 deg off, the
 * QP planning 57 rad/s^2 back to its target that never came). The joint feedback's integral then runs within
 * 0.6 rad of the reference rather than 5 deg (isometric alone: the lifted hip 8-16 deg off in all 7 cases;
 * measured, bench-stance.ts --balance qp --subtalar true --only mid).
 */
export const QP_ROBUST_OPTIONS: PoseControllerOptions = Object.freeze({
  forceVelocity: false,
  gains: Object.freeze({ integralBand: 0.6 }),
});

/** rad: a set target farther off than this, standing on both feet, is not reached (the 5 deg a pose is held to). */
const REACH_TOLERANCE = (5 * Math.PI) / 180;
/** s: how long a set target stays off, both feet down, before the stance says it cannot be reached. */
const REACH_TIME = 4;
/** N m and s: a wanted torque the muscles miss by more than this, this long, is said (checkShortfall). */
const SHORTFALL = 10;
const SHORT_TIME = 0.5;
/** A fall: the COM below this fraction of its height at the start (the line the standing benchmarks use). */
const FALLEN = 0.8;

/** What the last tick did, for readouts and tests (one object per controller, updated by every tick). */
export interface TickReport {
  /** Simulated time of the tick, s. */
  readonly time: number;
  /**
   * Static optimisation: iterations, convergence, sum of squared activations, largest torque residual (N m); under
   * the whole-body QP the same, its largest residual that of the supporting feet's accelerations (m/s^2, rad/s^2).
   */
  readonly optimisation: StaticOptimizationResult;
}

/** A target setTargets refused: its coordinate is not controlled ('unknown'), or its value not a finite number. */
export class TargetError extends Error {
  constructor(
    readonly coordinate: string,
    readonly reason: 'unknown' | 'not-finite',
    message: string,
  ) {
    super(message);
    this.name = 'TargetError';
  }
}

export class PoseController {
  /** The controlled coordinates (poseCoordinates.ts: hips, knees, ankles, lumbar), in the ragdoll's order. */
  readonly coordinates: readonly string[];
  /** The excitations of the last tick, in the plant's muscleNames order (reused by the next tick). */
  readonly excitations: Float64Array;
  readonly statics: RagdollStatics;
  /** With the pelvis free: the ground forces that hold and steer the body (null with the pelvis fixed). */
  readonly stance: Stance | null;
  /** With the pelvis free and balance 'qp': the whole-body QP (null otherwise). */
  readonly wholeBody: WholeBodyQP | null;
  private readonly accelerations: Float64Array;
  private readonly unitInertias: Float64Array;
  private readonly noHold: Float64Array;
  /** The coordinates the stance leaves to the balance (the supporting ankles), for the QP's weights. */
  private readonly balanceFree: Uint8Array;
  private readonly tendonForces: Float64Array;
  /** Under the whole-body QP: the COM integral on one support (x, z; m s) and the reference it gives (m). */
  private readonly comIntegral = new Float64Array(2);
  /** The ragdoll stands on subtalar feet (the QP's COM integral is theirs). */
  private readonly subtalarFeet: boolean;
  private readonly comReference = new Float64Array(2);
  /** Simulated time at which the foot to lift began to be unloaded (NaN: not unloading). */
  private unloadStarted = Number.NaN;
  private readonly qpIterations: number;
  private readonly hold: Float64Array;
  /** The targets the joints follow this tick (the stance may hold a lifted leg's back). */
  private readonly effectiveTargets: Float64Array;
  /** The stance must plan its support again (the targets changed). */
  private planned = false;
  readonly feedback: JointFeedback;
  readonly interval: number;
  private readonly solveOptions: { readonly maxIterations?: number };
  private readonly targetValues: Float64Array;
  /** Whether each coordinate's target was set; unset ones are held where they were at the first tick. */
  private readonly targetSet: Uint8Array;
  private readonly gainInertias: Float64Array;
  private readonly params: readonly MuscleParams[];
  private readonly rules: MuscleRules;
  private readonly forces: LinearForces;
  private readonly optimizer: StaticOptimizer;
  private readonly fiberLengths: Float64Array;
  private readonly activations: Float64Array;
  private readonly muscleStates: HeldMuscleStates;
  private readonly modelOutput = createMuscleModelOutput();
  private readonly ranges: readonly (readonly [number, number])[];
  private lastTime = Number.NaN;
  private started = false;
  /** Simulated time since which a set target has been off by more than REACH_TOLERANCE on both feet (NaN: none). */
  private offSince = Number.NaN;
  /** Whether the stance's problem is this controller's "not reached" (cleared with it). */
  private saysNotReached = false;
  /** When the muscles began to fall short of the wanted torques by SHORTFALL (NaN: they are not). */
  private shortSince = Number.NaN;
  /** The stance's problem is this controller's: muscles short of the torques (checkShortfall). */
  private saysShort = false;
  /** The COM's height above the soles at the first tick, m. */
  private standHeight = 0;
  private report: { time: number; optimisation: StaticOptimizationResult } | null = null;
  private readonly qpResult: StaticOptimizationResult = {
    iterations: 0,
    converged: false,
    free: 0,
    maxResidual: 0,
    sumSquares: 0,
  };

  constructor(
    model: Model,
    private readonly sim: Plant,
    options: PoseControllerOptions = {},
  ) {
    this.rules = options.rules ?? sim.rules;
    if (sim.muscleNames.some((name, i) => model.muscles[i]?.name !== name)) {
      throw new Error('controller: the plant and the model list different muscles');
    }
    const driven = poseCoordinates(model, sim.spec);
    this.coordinates = driven.map((c) => c.name);
    this.statics = new RagdollStatics(sim, this.coordinates);
    this.stance = sim.pelvis === 'free' ? new Stance(model, sim, this.statics) : null;
    const qp = sim.pelvis === 'free' && (options.balance ?? DEFAULT_BALANCE) === 'qp';
    const own: PoseControllerOptions = qp ? QP_ROBUST_OPTIONS : {};
    if (this.stance && qp) this.stance.liftMargin = QP_LIFT_MARGIN;
    this.wholeBody = qp
      ? new WholeBodyQP(sim, this.statics, { ...DEFAULT_WHOLE_BODY_GAINS, ...options.wholeBodyGains })
      : null;
    this.effectiveTargets = new Float64Array(this.coordinates.length);
    this.hold = new Float64Array(this.coordinates.length);
    const n = model.muscles.length;
    const m = this.coordinates.length;
    // The whole-body QP follows its targets more gently (its tasks share the accelerations; measured: at 15
    // rad/s quiet standing chattered, at 10 it stood).
    this.feedback = new JointFeedback(m, {
      ...DEFAULT_GAINS,
      ...(qp ? { frequency: QP_JOINT_FREQUENCY } : {}),
      ...own.gains,
      ...options.gains,
    });
    this.interval = Math.max(
      1,
      Math.round(options.interval ?? (qp ? QP_CONTROL_INTERVAL : DEFAULT_CONTROL_INTERVAL)),
    );
    const iterations = options.tickIterations ?? DEFAULT_TICK_ITERATIONS;
    this.solveOptions = Number.isFinite(iterations)
      ? { maxIterations: Math.max(1, Math.round(iterations)) }
      : {};
    this.params = sim.muscleParams;
    this.forces = createLinearForces(n);
    this.optimizer = new StaticOptimizer(n, m);
    // The muscle clamps its activation to its minimum (its control bounds), so the optimisation may not go
    // beyond them either.
    this.params.forEach((p, i) => {
      const mm = sim.muscleModels?.[i];
      this.optimizer.lower[i] = mm ? Math.max(mm.minControl, mm.minimumActivation) : p.minimumActivation;
    });
    this.excitations = new Float64Array(n);
    this.fiberLengths = new Float64Array(n);
    this.activations = new Float64Array(n);
    this.muscleStates = {
      fiberLengths: this.fiberLengths,
      mtuLengths: this.statics.mtuLengths,
      mtuSpeeds: (options.forceVelocity ?? own.forceVelocity ?? true) ? this.statics.mtuSpeeds : null,
      activations: this.activations,
    };
    this.targetValues = new Float64Array(m);
    this.targetSet = new Uint8Array(m);
    this.gainInertias = new Float64Array(m);
    this.ranges = driven.map((c) => c.range);
    this.accelerations = new Float64Array(m);
    this.unitInertias = new Float64Array(m).fill(1);
    this.noHold = new Float64Array(m);
    this.balanceFree = new Uint8Array(m);
    this.tendonForces = new Float64Array(n);
    this.subtalarFeet = sim.coordinateNames.includes('subtalar_angle_r');
    this.qpIterations = Number.isFinite(iterations) ? QP_TICK_ITERATIONS : Number.POSITIVE_INFINITY;
  }

  /**
   * Sets the targets of the named coordinates (rad, OpenSim names and signs), clamped to the ragdoll's ranges;
   * the others keep theirs. Throws a TargetError on a name that is not a controlled coordinate or a value that
   * is not a finite number (the one check of targets: the CLI words its own message from it).
   */
  setTargets(targets: Readonly<Record<string, unknown>>): void {
    for (const [name, value] of Object.entries(targets)) {
      const k = this.coordinates.indexOf(name);
      if (k < 0) {
        throw new TargetError(
          name,
          'unknown',
          `controller: ${name} is not a muscle-driven coordinate (${this.coordinates.join(', ')})`,
        );
      }
      if (typeof value !== 'number' || !Number.isFinite(value))
        throw new TargetError(
          name,
          'not-finite',
          `controller: the target of ${name} must be a finite number`,
        );
      const [lo, hi] = this.ranges[k]!;
      this.targetValues[k] = Math.min(hi, Math.max(lo, value));
      this.targetSet[k] = 1;
      this.planned = false;
    }
    this.clearNotReached();
    this.shortSince = Number.NaN;
    this.clearShort();
  }

  /** Every target to the current pose, the reference there at rest (e.g. to let go of the set targets). */
  holdCurrentPose(): void {
    this.statics.update();
    this.targetValues.set(this.statics.q);
    this.targetSet.fill(1);
    this.feedback.start(this.statics.q);
  }

  /**
   * After Simulation.reset(): the next tick starts again from the body's pose (the reference there, the
   * integral cleared); the targets that were set stay, the others are held at the pose the next tick finds.
   */
  reset(): void {
    for (let k = 0; k < this.coordinates.length; k++) if (this.targetSet[k] !== 1) this.targetValues[k] = 0;
    this.started = false;
    this.planned = false;
    this.lastTime = Number.NaN;
    this.offSince = Number.NaN;
    this.clearNotReached();
    this.shortSince = Number.NaN;
    this.clearShort();
    this.optimizer.reset();
    this.report = null;
  }

  /** The targets by coordinate name (rad): the ones set, and after the first tick the held ones too. */
  get targets(): Record<string, number> {
    const out: Record<string, number> = {};
    this.coordinates.forEach((c, k) => {
      if (this.targetSet[k] === 1 || this.started) out[c] = this.targetValues[k]!;
    });
    return out;
  }

  /** The last tick's report (null before the first). */
  get lastTick(): TickReport | null {
    return this.report;
  }

  /**
   * Advances the simulation n physics steps, ticking before every `interval`-th step (counted by sim.steps). With
   * the pelvis free, a run the controller starts at t = 0 starts from the controller's activations, the fibers at
   * equilibrium (the first tick, repeated as the fibers settle), so the body does not sag while they activate.
   */
  step(n = 1): void {
    for (let i = 0; i < n; i++) {
      if (this.stance && !this.started && this.sim.steps === 0) {
        for (let k = 0; k < START_ITERATIONS; k++) {
          this.tick();
          this.sim.equilibrateMuscles();
        }
      }
      if (this.sim.steps % this.interval === 0 || !this.started) this.tick();
      this.sim.step(1);
    }
  }

  /**
   * One control tick at the simulation's current state: computes the excitations, sets them on the
   * simulation and returns them (muscleNames order; the array is reused by the next tick).
   */
  tick(): Float64Array {
    const sim = this.sim;
    const st = this.statics;
    st.update();
    const m = this.coordinates.length;
    if (!this.started) {
      for (let k = 0; k < m; k++) if (this.targetSet[k] !== 1) this.targetValues[k] = st.q[k]!;
      this.feedback.start(st.q);
      this.stance?.start();
      if (this.stance) this.standHeight = this.stance.com[1]! - this.stance.soles[1]!;
      this.wholeBody?.start();
      this.comIntegral.fill(0);
      this.started = true;
    }
    const now = sim.time;
    const dt = Number.isFinite(this.lastTime) ? Math.max(0, now - this.lastTime) : 0;
    this.lastTime = now;
    const opt = this.optimizer;
    if (this.wholeBody) return this.tickWholeBody(dt, now);
    let hold = st.holdTorques;
    let targets: Float64Array = this.targetValues;
    if (this.stance) {
      if (!this.planned) this.stance.plan(this.targetValues, this.targetSet);
      this.planned = true;
      this.stance.update(this.hold);
      this.stance.effectiveTargets(
        this.targetValues,
        this.effectiveTargets,
        this.feedback.free,
        this.feedback.integral,
      );
      hold = this.hold;
      targets = this.effectiveTargets;
    }
    if (this.stance) this.checkReached(now, st.q);
    this.feedback.update(dt, targets, st.q, st.qdot, st.inertias, hold, opt.torques, this.gainInertias);
    // When the muscles cannot give every torque, the shortfall is shared as accelerations, not as N m: a newton
    // metre missing at the hip rotation (0.06 kg m^2) would spin it, at the hip flexion (3 kg m^2) not.
    for (let k = 0; k < m; k++) opt.rho[k] = DEFAULT_RHO / this.gainInertias[k]!;
    this.linearForces();
    opt.momentArms.set(st.momentArms);
    const result = opt.solve(this.forces, this.excitations, this.solveOptions);
    if (this.stance) this.checkShortfall(now);
    sim.setExcitationValues(this.excitations);
    if (this.report === null) this.report = { time: now, optimisation: result };
    else this.report.time = now;
    return this.excitations;
  }

  /**
   * Standing on both feet, legs, pelvis and ground are one closed loop: set targets that would move a foot (legs
   * drawn together, one foot ahead of the other) cannot all be met without a step. When a set target has stayed more than
   * REACH_TOLERANCE off for REACH_TIME, the stance says which and why (its problem, which the page shows); it
   * clears once they are met or the targets change.
   */
  private checkReached(now: number, q: Float64Array): void {
    const stance = this.stance!;
    let worst = 0;
    for (let k = 0; k < this.coordinates.length; k++) {
      if (this.targetSet[k] === 1) worst = Math.max(worst, Math.abs(q[k]! - this.targetValues[k]!));
    }
    if (stance.support !== 'both' || worst <= REACH_TOLERANCE) {
      this.offSince = Number.NaN;
      this.clearNotReached();
      return;
    }
    if (Number.isNaN(this.offSince)) this.offSince = now;
    if (now - this.offSince < REACH_TIME || stance.problem !== null) return;
    const off = this.coordinates.filter(
      (_, k) => this.targetSet[k] === 1 && Math.abs(q[k]! - this.targetValues[k]!) > REACH_TOLERANCE,
    );
    stance.problem =
      `standing on both feet, ${off.join(', ')} cannot reach ${off.length > 1 ? 'their targets' : 'its target'} ` +
      `(${((worst * 180) / Math.PI).toFixed(1)} deg off after ${REACH_TIME} s): with both soles where they are, ` +
      'legs, pelvis and ground make one closed loop that cannot take every set of angles (a pose with one foot ' +
      'ahead of the other, a lunge, needs a step, which standing in place cannot make)';
    this.saysNotReached = true;
  }

  /**
   * Standing, muscles that cannot give the torques the targets and the balance want (the optimisation's bounds
   * bind: every muscle crossing the coordinate at its most) let the body sink, and a pose at the edge of their
   * strength gives way. When a coordinate has lacked more than SHORTFALL for SHORT_TIME, the stance says which,
   * by how much and that the body may give way; it clears below half of that, or when the targets change.
   */
  private checkShortfall(now: number): void {
    const opt = this.optimizer;
    let worst = 0;
    let at = -1;
    for (let k = 0; k < this.coordinates.length; k++) {
      const short = Math.abs(opt.torques[k]! - opt.achieved[k]!);
      if (short > worst) {
        worst = short;
        at = k;
      }
    }
    if (worst < 0.5 * SHORTFALL) {
      this.shortSince = Number.NaN;
      // Once the body has given way (COM below FALLEN of its start height), what made it stays said.
      const stance = this.stance!;
      if (stance.com[1]! - stance.soles[1]! >= FALLEN * this.standHeight) this.clearShort();
      return;
    }
    if (worst < SHORTFALL) return;
    if (Number.isNaN(this.shortSince)) this.shortSince = now;
    const stance = this.stance!;
    if (now - this.shortSince < SHORT_TIME || stance.problem !== null) return;
    stance.problem =
      `the muscles fall short of what standing at these targets needs: ${this.coordinates[at]} gets ` +
      `${worst.toFixed(0)} N m less than the ${Math.abs(opt.torques[at]!).toFixed(0)} N m wanted, its muscles at the ` +
      `most they can give (for ${SHORT_TIME} s): the body sinks and may give way`;
    this.saysShort = true;
  }

  private clearShort(): void {
    if (!this.saysShort) return;
    if (this.stance) this.stance.problem = null;
    this.saysShort = false;
  }

  private clearNotReached(): void {
    if (!this.saysNotReached) return;
    if (this.stance) this.stance.problem = null;
    this.saysNotReached = false;
  }

  /** Every muscle's force linear in activation at its state (this.forces) and its activation bounds. */
  private linearForces(): void {
    const opt = this.optimizer;
    this.sim.fiberLengths(this.fiberLengths);
    this.sim.activations(this.activations);
    const n = this.params.length;
    const models = this.sim.muscleModels;
    for (let i = 0; i < n; i++) {
      if (models) modelForceAt(models[i]!, this.muscleStates, i, this.forces, i, this.modelOutput);
      else heldFiberForceAt(this.params[i]!, this.muscleStates, i, this.rules, this.forces, i);
      opt.upper[i] = Math.max(opt.lower[i]!, this.forces.maxActivation[i]!);
    }
  }

  /**
   * A tick of the whole-body QP (wholeBody.ts): the stance plans the support and where the COM goes (a lifted
   * leg waits until the COM is over the other foot, both feet loaded meanwhile), the joint feedback gives each
   * controlled coordinate's wanted acceleration, and the QP the activations.
   */
  private tickWholeBody(dt: number, now: number): Float64Array {
    const st = this.statics;
    const stance = this.stance!;
    const wb = this.wholeBody!;
    if (!this.planned) stance.plan(this.targetValues, this.targetSet);
    this.planned = true;
    stance.track();
    this.checkReached(now, st.q);
    // The lifted leg's feedback integral cleared at the lift, as under the stance (what the waiting leg
    // integrated against the ground held the lifted hip 20-25 deg off its target: the integral's limit).
    stance.effectiveTargets(
      this.targetValues,
      this.effectiveTargets,
      this.balanceFree,
      this.feedback.integral,
    );
    // On one support, the COM steered to its reference plus the integral of its error (the QP's COM task,
    // sharing the accelerations with the others, stops short: a centimetre on subtalar feet, where the lift
    // waits for it).
    const zi = this.comIntegral;
    const gains = wb.gains;
    const T = gains.comIntegralTime;
    if (stance.support === 'both' || !(T > 0) || !this.subtalarFeet) zi.fill(0);
    else {
      const limit = gains.comIntegralLimit * T;
      for (let a = 0; a < 2; a++) {
        const e = stance.comReference[a]! - stance.com[2 * a]!;
        zi[a] = Math.min(limit, Math.max(-limit, zi[a]! + e * dt));
      }
    }
    for (let a = 0; a < 2; a++) this.comReference[a] = stance.comReference[a]! + (T > 0 ? zi[a]! / T : 0);
    // A lift: once the COM is over the support, the other foot is unloaded over UNLOAD_TIME (its leg still
    // waiting), then its contacts and rows go and its leg follows its targets.
    const over = stance.support !== 'both' && stance.overSupport;
    if (!over) this.unloadStarted = Number.NaN;
    else if (Number.isNaN(this.unloadStarted)) this.unloadStarted = now;
    const unloading = over && now - this.unloadStarted < UNLOAD_TIME;
    const liftedFoot = stance.support === 'right' ? 1 : 0;
    wb.loadLimit.fill(Number.POSITIVE_INFINITY);
    if (unloading) {
      const weight = this.sim.spec.totalMass * this.sim.gravity;
      wb.loadLimit[liftedFoot] = weight * (1 - (now - this.unloadStarted) / UNLOAD_TIME);
      const side = liftedFoot === 0 ? '_r' : '_l';
      for (let k = 0; k < this.coordinates.length; k++) {
        const c = this.coordinates[k]!;
        if (!c.startsWith('lumbar') && c.endsWith(side)) this.effectiveTargets[k] = st.q[k]!;
      }
    }
    // Unit inertias and no hold torque: the feedback's "torques" are then the wanted accelerations.
    this.feedback.update(
      dt,
      this.effectiveTargets,
      st.q,
      st.qdot,
      this.unitInertias,
      this.noHold,
      this.accelerations,
      this.gainInertias,
    );
    this.linearForces();
    const opt = this.optimizer;
    const lifted = over && !unloading;
    const support = !lifted ? 3 : stance.support === 'right' ? 1 : 2;
    this.sim.forces(this.tendonForces);
    const solved = wb.solve(
      this.forces,
      this.tendonForces,
      opt.lower,
      opt.upper,
      support,
      this.comReference,
      this.accelerations,
      this.targetSet,
      this.balanceFree,
      this.excitations,
      this.qpIterations,
    );
    // The chosen ground forces as the stance's readouts: per-foot shares and the centre of pressure.
    let total = 0;
    let cx = 0;
    let cy = 0;
    let cz = 0;
    for (let f = 0; f < 2; f++) {
      let fy = 0;
      for (let c = 0; c < 4; c++) {
        const o = 3 * (4 * f + c);
        const n = wb.cornerForces[o + 1]!;
        fy += n;
        cx += n * stance.soles[12 * f + 3 * c]!;
        cy += n * stance.soles[12 * f + 3 * c + 1]!;
        cz += n * stance.soles[12 * f + 3 * c + 2]!;
      }
      stance.shares[f] = fy;
      total += fy;
    }
    for (let f = 0; f < 2; f++) stance.shares[f] = total > 0 ? stance.shares[f]! / total : 0;
    stance.centreOfPressure[0] = total > 0 ? cx / total : stance.com[0]!;
    stance.centreOfPressure[1] = total > 0 ? cy / total : 0;
    stance.centreOfPressure[2] = total > 0 ? cz / total : stance.com[2]!;
    this.sim.setExcitationValues(this.excitations);
    const result = this.qpResult;
    result.iterations = solved.iterations;
    result.converged = solved.converged;
    result.free = solved.free;
    let sum = 0;
    for (let i = 0; i < this.excitations.length; i++) sum += this.excitations[i]! * this.excitations[i]!;
    result.sumSquares = sum;
    result.maxResidual = wb.footResidual;
    if (this.report === null) this.report = { time: now, optimisation: result };
    else this.report.time = now;
    return this.excitations;
  }
}
