// Every muscle's path compiled for the physics step: updates from body poses that come from the physics
// engine (not from forward kinematics) into preallocated flat arrays. This file wires the parts together:
// the lookup tables built once from the Model (tables.ts), the per-step state the passes write (state.ts),
// and the passes: full (fullPass.ts: every point, as the readable API geometry.ts places them), lean
// (leanPass.ts: the physics step's, no points placed inside one body, the points computed on first read), the
// wrapping muscles' (wrapPass.ts: their WrappedPaths, after either),
// speeds (speeds.ts), and the force accumulations (wrenches.ts, generalizedForces.ts). Every pass places
// points by placement.ts and measures segments by segment.ts.

import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import type { AnyModel } from '../schema.ts';
import { fullPass } from './fullPass.ts';
import { generalizedForceAccumulation } from './generalizedForces.ts';
import { leanPass } from './leanPass.ts';
import { evaluateLocals } from './placement.ts';
import { speedsPass } from './speeds.ts';
import { pathState, takeInputs } from './state.ts';
import { pathTables } from './tables.ts';
import type { WrappedPathOptions } from './wrap/wrappedPath.ts';
import { wrapPass } from './wrapPass.ts';
import { wrenchAccumulation } from './wrenches.ts';

export { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE };

export interface CompiledPaths {
  /** Muscle names, in the model's order: index m of every per-muscle array. */
  readonly muscles: readonly string[];
  readonly bodyOrder: readonly string[];
  readonly coordinateOrder: readonly string[];
  /**
   * Point slots: muscle m owns slots first[m] .. first[m] + capacity[m] - 1 (capacity = its path points, and two
   * tangent points per wrap); after update() its active points fill the first count[m] of them, in path order
   * (a wrapping muscle's: its wrapped path, tangent points included, index -1).
   */
  readonly first: Int32Array;
  readonly capacity: Int32Array;
  readonly count: Int32Array;
  /** Per slot: active point location in ground (xyz). */
  readonly points: Float64Array;
  /** Per slot: index into bodyOrder of the point's body (-1: ground, which takes no force). */
  readonly pointBody: Int32Array;
  /** Per slot: index of the point in the muscle's path (schema Muscle.path); -1 for a tangent point. */
  readonly pointIndex: Int32Array;
  /**
   * Per slot: the force on the point per newton of tension (xyz; each segment pulls its ends together; on a
   * wrapped path OpenSim's produceForces, zero inside one body's run of points).
   */
  readonly directions: Float64Array;
  /** Per muscle: MTU length (m). */
  readonly lengths: Float64Array;
  /** Per muscle: lengthening speed (m/s), written by updateSpeeds(). */
  readonly speeds: Float64Array;
  /** Recomputes points, bodies, counts, directions and lengths. */
  update(bodyPoses: Float64Array, q: Float64Array): void;
  /**
   * The physics step's update: lengths, and what accumulateWrenches and accumulateGeneralizedForces need, at
   * less cost (segments within one body are not placed in ground). Lengths agree with update()'s to rounding;
   * count, points, pointBody, pointIndex and directions are computed on first read afterwards.
   */
  updateLengths(bodyPoses: Float64Array, q: Float64Array): void;
  /**
   * Lengthening speeds at the last update()'s configuration from body velocities and coordinate speeds
   * (these only matter for moving points): dL/dt = -sum over points of direction . velocity.
   */
  updateSpeeds(bodyVelocities: Float64Array, qdot: Float64Array): void;
  /**
   * Sums tension[m] * directions over every active point into one force and one torque (about the body
   * frame's origin, from the last update's poses) per body, all in ground; overwrites `out`. Computed from the
   * segments between two bodies only (within one body a segment's two pulls cancel), after update() or
   * updateLengths() alike.
   */
  accumulateWrenches(tensions: Float64Array, out: Float64Array): void;
  /**
   * Per coordinate (N m): the generalized force of the moving points sliding in their bodies under
   * tension[m] (dP/dq in ground . force on P); overwrites `out`.
   */
  accumulateGeneralizedForces(tensions: Float64Array, out: Float64Array): void;
}

/**
 * Compiles every muscle of the model for bodies and coordinates in the given orders. A body named "ground"
 * may be left out of bodyOrder (it stays at the origin); every other body holding a path point, and every
 * coordinate a conditional or moving point reads, must be listed.
 */
export function compilePaths(
  model: AnyModel,
  bodyOrder: readonly string[],
  coordinateOrder: readonly string[],
  /** The wrapping muscles' WrappedPath options (warmStart: wrappedPath.ts). */
  wrapOptions: WrappedPathOptions = {},
): CompiledPaths {
  const tables = pathTables(model, bodyOrder, coordinateOrder, wrapOptions);
  const state = pathState(tables);
  // Each pass is a closure over the tables and state, made once here as the passes were closures before: with
  // one compiled path set in a process (the simulation's), V8 compiles each pass for these very arrays.
  const full = fullPass(tables, state);
  const lean = leanPass(tables, state);
  const speeds = speedsPass(tables, state);
  const wrenches = wrenchAccumulation(state);
  const generalizedForces = generalizedForceAccumulation(tables, state);
  const wraps = wrapPass(tables, state);

  /** The points of the last inputs, by a full pass that keeps the lean pass's lengths, if they are stale. */
  function freshPoints(): void {
    if (!state.pointsFresh && state.updated) {
      full(false);
      // The full pass rewrote the crossings and moving points without the wrapping muscles': theirs again, with
      // their slots, which the lean update left.
      wraps.emit(true);
    }
  }

  function requireUpdate(what: string): void {
    if (!state.updated) throw new Error(`compilePaths: ${what} before update`);
  }

  return {
    muscles: tables.muscles,
    bodyOrder: tables.bodyOrder,
    coordinateOrder: tables.coordinateOrder,
    first: tables.first,
    capacity: tables.capacity,
    get count() {
      freshPoints();
      return state.count;
    },
    get points() {
      freshPoints();
      return state.points;
    },
    get pointBody() {
      freshPoints();
      return state.pointBody;
    },
    get pointIndex() {
      freshPoints();
      return state.pointIndex;
    },
    get directions() {
      freshPoints();
      return state.directions;
    },
    lengths: state.lengths,
    speeds: state.speeds,
    update(bodyPoses, q) {
      takeInputs(state, bodyPoses, q);
      evaluateLocals(tables, state);
      full(true);
      wraps.compute();
      wraps.emit(true);
    },
    updateLengths(bodyPoses, q) {
      takeInputs(state, bodyPoses, q);
      evaluateLocals(tables, state);
      lean();
      wraps.compute();
      wraps.emit(false);
    },
    updateSpeeds(bodyVelocities, qdot) {
      requireUpdate('updateSpeeds');
      freshPoints();
      speeds(bodyVelocities, qdot);
    },
    accumulateWrenches(tensions, out) {
      requireUpdate('accumulateWrenches');
      wrenches(tensions, out);
    },
    accumulateGeneralizedForces(tensions, out) {
      requireUpdate('accumulateGeneralizedForces');
      generalizedForces(tensions, out);
    },
  };
}
