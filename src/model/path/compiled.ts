// Every muscle's path compiled for the physics step: updates from body poses that come from the physics
// engine (not from forward kinematics) into preallocated flat arrays. update() gives the readable API's
// (geometry.ts) points, lengths and directions, with segments.ts's polyline arithmetic inlined in its order and
// the moving points' splines evaluated by one FunctionBank pass; updateLengths() is the physics step's cheaper
// pass (no points placed inside one body).

import { FunctionBank } from '../function/functionBank.ts';
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import { quatToMatrix, rotateInto } from '../math/quat.ts';
import type { Model } from '../schema.ts';
import { CONDITIONAL, CompiledPoint, FIXED, MOVING } from './point.ts';

export { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE };

export interface CompiledPaths {
  /** Muscle names, in the model's order: index m of every per-muscle array. */
  readonly muscles: readonly string[];
  readonly bodyOrder: readonly string[];
  readonly coordinateOrder: readonly string[];
  /**
   * Point slots: muscle m owns slots first[m] .. first[m] + capacity[m] - 1 (capacity = its path points);
   * after update() its active points fill the first count[m] of them, in path order.
   */
  readonly first: Int32Array;
  readonly capacity: Int32Array;
  readonly count: Int32Array;
  /** Per slot: active point location in ground (xyz). */
  readonly points: Float64Array;
  /** Per slot: index into bodyOrder of the point's body (-1: ground, which takes no force). */
  readonly pointBody: Int32Array;
  /** Per slot: index of the point in the muscle's path (schema Muscle.path). */
  readonly pointIndex: Int32Array;
  /** Per slot: the force on the point per newton of tension (xyz; each segment pulls its ends together). */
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
  model: Model,
  bodyOrder: readonly string[],
  coordinateOrder: readonly string[],
): CompiledPaths {
  const bodyIndex = new Map(bodyOrder.map((b, i) => [b, i]));
  const coordinateIndex = new Map(coordinateOrder.map((c, i) => [c, i]));
  const coordinateOf = (name: string) => {
    const i = coordinateIndex.get(name);
    if (i === undefined) throw new Error(`compilePaths: coordinate ${name} is not in coordinateOrder`);
    return i;
  };
  const bodyOf = (name: string) => {
    const i = bodyIndex.get(name);
    if (i !== undefined) return i;
    if (name === 'ground') return -1;
    throw new Error(`compilePaths: body ${name} is not in bodyOrder`);
  };

  const nMuscles = model.muscles.length;
  const first = new Int32Array(nMuscles);
  const capacity = new Int32Array(nMuscles);
  const compiled: CompiledPoint[] = [];
  const compiledBody: number[] = [];
  model.muscles.forEach((m, k) => {
    first[k] = compiled.length;
    capacity[k] = m.path.length;
    for (const p of m.path) {
      compiled.push(CompiledPoint.of(p, coordinateOf));
      compiledBody.push(bodyOf(p.body));
    }
  });
  const nSlots = compiled.length;
  const sourceBody = Int32Array.from(compiledBody);
  // Per source point, flat for the per-step loop: its kind, a conditional point's coordinate and widened range
  // (as CompiledPoint.isActive reads them), and the body-frame location of the points that do not move in
  // their body, evaluated once by the same CompiledPoint.local.
  const kind = Uint8Array.from(compiled, (p) => p.kind);
  const conditionCoordinate = Int32Array.from(compiled, (p) => p.coordinate);
  const conditionLo = Float64Array.from(compiled, (p) => p.lo);
  const conditionHi = Float64Array.from(compiled, (p) => p.hi);
  const fixedLocal = new Float64Array(3 * nSlots);
  const noCoordinates = new Float64Array(coordinateOrder.length);
  compiled.forEach((p, s) => {
    if (!p.moves) p.local(noCoordinates, fixedLocal, 3 * s);
  });

  // Per slot: the length of the segment from the source point before it, when both sit still in one body
  // (fixed or conditional points): a constant (NaN otherwise).
  const restLength = new Float64Array(nSlots).fill(Number.NaN);
  for (let m = 0; m < nMuscles; m++) {
    for (let s = first[m]! + 1; s < first[m]! + capacity[m]!; s++) {
      if (kind[s] === MOVING || kind[s - 1] === MOVING || sourceBody[s] !== sourceBody[s - 1]) continue;
      restLength[s] = localDistance(s - 1, s);
    }
  }
  // The moving points' functions, all evaluated in one FunctionBank call a pass: per moving point j (source
  // point movingPoints[j]), functions 3j..3j+2 give x, y, z in its body, of coordinates movingArgument[3j..].
  const movingPoints = compiled.flatMap((p, s) => (p.moves ? [s] : []));
  const movingIndex = new Int32Array(nSlots).fill(-1);
  movingPoints.forEach((s, j) => {
    movingIndex[s] = j;
  });
  const movingArgument = Int32Array.from(
    movingPoints.flatMap((s) => [compiled[s]!.cx, compiled[s]!.cy, compiled[s]!.cz]),
  );
  const movingFunctions = new FunctionBank(
    movingPoints.flatMap((s) => [compiled[s]!.fx!, compiled[s]!.fy!, compiled[s]!.fz!]),
    Array.from(movingArgument),
  );
  // Their locations in the body and slopes d(location)/d(coordinate), from the last pass.
  const movingLocal = new Float64Array(3 * movingPoints.length);
  const movingRate = new Float64Array(3 * movingPoints.length);
  // Per source point: the coordinates a moving point follows (-1 padded), for its generalized forces.
  const movingCoordinates = new Int32Array(3 * nSlots).fill(-1);
  compiled.forEach((p, s) => {
    if (!p.moves) return;
    p.ownCoordinates().forEach((c, i) => {
      movingCoordinates[3 * s + i] = c;
    });
  });

  const count = new Int32Array(nMuscles);
  const points = new Float64Array(3 * nSlots);
  const pointBody = new Int32Array(nSlots);
  const pointIndex = new Int32Array(nSlots);
  const directions = new Float64Array(3 * nSlots);
  const lengths = new Float64Array(nMuscles);
  const speeds = new Float64Array(nMuscles);
  // Copies of the last update's inputs, for updateSpeeds, accumulateWrenches and the per-point arrays.
  const lastPoses = new Float64Array(POSE_STRIDE * bodyOrder.length);
  const lastQ = new Float64Array(coordinateOrder.length);
  let updated = false;
  /** Whether count, points, pointBody, pointIndex and directions are those of the last update's inputs. */
  let pointsFresh = false;
  // The segments between two different bodies (crossings), in muscle order: muscle, the bodies of the two
  // ends (A, B), each end's offset from its body's origin in ground (R * local), and the unit vector from A's
  // end to B's. Only they move the bodies: the two ends of a segment within one body pull on that body
  // equally and oppositely along one line, so their forces and torques cancel exactly.
  const crossMuscle = new Int32Array(nSlots);
  const crossA = new Int32Array(nSlots);
  const crossB = new Int32Array(nSlots);
  const crossOffsetA = new Float64Array(3 * nSlots);
  const crossOffsetB = new Float64Array(3 * nSlots);
  const crossUnit = new Float64Array(3 * nSlots);
  let crossings = 0;
  // The active moving points, in muscle order: source index, muscle, body and direction (as `directions`).
  const movingSource = new Int32Array(nSlots);
  const movingMuscle = new Int32Array(nSlots);
  const movingBody = new Int32Array(nSlots);
  const movingDirection = new Float64Array(3 * nSlots);
  let movingCount = 0;
  // Each body's rotation matrix (row-major), from its quaternion once per update.
  const rotations = new Float64Array(9 * bodyOrder.length);
  const moved = new Float64Array(3);

  function localDistance(a: number, b: number): number {
    const dx = fixedLocal[3 * b]! - fixedLocal[3 * a]!;
    const dy = fixedLocal[3 * b + 1]! - fixedLocal[3 * a + 1]!;
    const dz = fixedLocal[3 * b + 2]! - fixedLocal[3 * a + 2]!;
    return Math.sqrt(dx * dx + dy * dy + dz * dz);
  }

  /** Copies the inputs and makes the rotation matrices. */
  function takeInputs(bodyPoses: Float64Array, q: Float64Array): void {
    if (bodyPoses.length < lastPoses.length || q.length < lastQ.length) {
      throw new Error(
        `compilePaths: update needs ${lastPoses.length} pose and ${lastQ.length} coordinate values`,
      );
    }
    // Plain loops: subarray() would allocate a view every step.
    for (let i = 0; i < lastPoses.length; i++) lastPoses[i] = bodyPoses[i]!;
    for (let i = 0; i < lastQ.length; i++) lastQ[i] = q[i]!;
    for (let b = 0, nb = bodyOrder.length; b < nb; b++)
      quatToMatrix(lastPoses, POSE_STRIDE * b + 3, rotations, 9 * b);
    updated = true;
  }

  function update(bodyPoses: Float64Array, q: Float64Array): void {
    takeInputs(bodyPoses, q);
    updatePoints(true);
  }

  function updateLengths(bodyPoses: Float64Array, q: Float64Array): void {
    takeInputs(bodyPoses, q);
    pointsFresh = false;
    leanPass();
  }

  function freshPoints(): void {
    if (!pointsFresh && updated) updatePoints(false);
  }

  /**
   * Every active point in ground, with counts, bodies, directions, crossings and moving points (and, with
   * writeLengths, the lengths), in one flat load-lean pass: the current body's transform and the previous point
   * and segment held in locals, each direction written once. The arithmetic and its order are segments.ts's
   * polyline's (so the readable API and this agree bit for bit): a point's direction is (0 - unit of the
   * segment before) + unit of the segment after, a zero-length segment adding nothing. Crossings and moving
   * points come out with the same bits as leanPass's.
   */
  function updatePoints(writeLengths: boolean): void {
    const q = lastQ;
    const poses = lastPoses;
    // Without writeLengths this runs from freshPoints, after a leanPass that evaluated them at these q.
    if (writeLengths) movingFunctions.evaluate(q, movingLocal, movingRate);
    // The body whose transform the locals hold (-1: ground, the identity; -2: none yet).
    let body = -2;
    let r0 = 1;
    let r1 = 0;
    let r2 = 0;
    let r3 = 0;
    let r4 = 1;
    let r5 = 0;
    let r6 = 0;
    let r7 = 0;
    let r8 = 1;
    let ox = 0;
    let oy = 0;
    let oz = 0;
    let nc = 0;
    let nm = 0;
    for (let m = 0; m < nMuscles; m++) {
      const start = first[m]!;
      let slot = start;
      let length = 0;
      // The previous point (in ground, and from its body's origin), its body and kind, and the unit vector of
      // the segment ending there (0 if none or zero-length).
      let qx = 0;
      let qy = 0;
      let qz = 0;
      let sx = 0;
      let sy = 0;
      let sz = 0;
      let qb = -2;
      let ux = 0;
      let uy = 0;
      let uz = 0;
      for (let s = start, end = start + capacity[m]!; s < end; s++) {
        let x: number;
        let y: number;
        let z: number;
        const k = kind[s]!;
        if (k === MOVING) {
          const j = 3 * movingIndex[s]!;
          x = movingLocal[j]!;
          y = movingLocal[j + 1]!;
          z = movingLocal[j + 2]!;
        } else {
          if (k === CONDITIONAL) {
            const v = q[conditionCoordinate[s]!]!;
            if (!(v >= conditionLo[s]! && v <= conditionHi[s]!)) continue;
          }
          x = fixedLocal[3 * s]!;
          y = fixedLocal[3 * s + 1]!;
          z = fixedLocal[3 * s + 2]!;
        }
        const b = sourceBody[s]!;
        let rx = x;
        let ry = y;
        let rz = z;
        let px = x;
        let py = y;
        let pz = z;
        if (b >= 0) {
          if (b !== body) {
            body = b;
            const r = 9 * b;
            r0 = rotations[r]!;
            r1 = rotations[r + 1]!;
            r2 = rotations[r + 2]!;
            r3 = rotations[r + 3]!;
            r4 = rotations[r + 4]!;
            r5 = rotations[r + 5]!;
            r6 = rotations[r + 6]!;
            r7 = rotations[r + 7]!;
            r8 = rotations[r + 8]!;
            const t = POSE_STRIDE * b;
            ox = poses[t]!;
            oy = poses[t + 1]!;
            oz = poses[t + 2]!;
          }
          rx = r0 * x + r1 * y + r2 * z;
          ry = r3 * x + r4 * y + r5 * z;
          rz = r6 * x + r7 * y + r8 * z;
          px = rx + ox;
          py = ry + oy;
          pz = rz + oz;
        }
        const o = 3 * slot;
        points[o] = px;
        points[o + 1] = py;
        points[o + 2] = pz;
        let vx = 0;
        let vy = 0;
        let vz = 0;
        if (slot > start) {
          // The segment from the previous point: each end pulled toward the other.
          const dx = px - qx;
          const dy = py - qy;
          const dz = pz - qz;
          const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
          length += len;
          if (len > 0) {
            const inv = 1 / len;
            vx = dx * inv;
            vy = dy * inv;
            vz = dz * inv;
          }
          // The previous point is complete: pulled back along the segment before, on along this one.
          const dpx = 0 - ux + vx;
          const dpy = 0 - uy + vy;
          const dpz = 0 - uz + vz;
          directions[o - 3] = dpx;
          directions[o - 2] = dpy;
          directions[o - 1] = dpz;
          if (b !== qb) {
            crossMuscle[nc] = m;
            crossA[nc] = qb;
            crossB[nc] = b;
            setTriple(crossOffsetA, nc, sx, sy, sz);
            setTriple(crossOffsetB, nc, rx, ry, rz);
            setTriple(crossUnit, nc, vx, vy, vz);
            nc++;
          }
          if (nm > 0 && movingSource[nm - 1] === start + pointIndex[slot - 1]!) {
            setTriple(movingDirection, nm - 1, dpx, dpy, dpz);
          }
        }
        if (k === MOVING) {
          movingSource[nm] = s;
          movingMuscle[nm] = m;
          movingBody[nm] = b;
          nm++;
        }
        ux = vx;
        uy = vy;
        uz = vz;
        qx = px;
        qy = py;
        qz = pz;
        sx = rx;
        sy = ry;
        sz = rz;
        qb = b;
        pointBody[slot] = b;
        pointIndex[slot] = s - start;
        slot++;
      }
      if (slot > start) {
        const o = 3 * (slot - 1);
        directions[o] = 0 - ux;
        directions[o + 1] = 0 - uy;
        directions[o + 2] = 0 - uz;
        if (nm > 0 && movingSource[nm - 1] === start + pointIndex[slot - 1]!) {
          setTriple(movingDirection, nm - 1, 0 - ux, 0 - uy, 0 - uz);
        }
      }
      count[m] = slot - start;
      if (writeLengths) lengths[m] = length;
    }
    crossings = nc;
    movingCount = nm;
    pointsFresh = true;
  }

  /**
   * The physics step's pass (updateLengths): only what the MTU lengths, the body wrenches and the moving
   * points' generalized forces need. A segment between two points that sit still in one body has a constant
   * length (restLength), so its ends are not even placed in ground; only the ends of the other segments
   * (crossings, and those with a moving point) are, with the same arithmetic as updatePoints.
   */
  function leanPass(): void {
    // The closure's arrays in locals: V8 reloads context slots inside the loop (8% of this pass, measured).
    const kind_ = kind;
    const fixedLocal_ = fixedLocal;
    const sourceBody_ = sourceBody;
    const conditionCoordinate_ = conditionCoordinate;
    const conditionLo_ = conditionLo;
    const conditionHi_ = conditionHi;
    const restLength_ = restLength;
    const rotations_ = rotations;
    const crossMuscle_ = crossMuscle;
    const crossA_ = crossA;
    const crossB_ = crossB;
    const crossOffsetA_ = crossOffsetA;
    const crossOffsetB_ = crossOffsetB;
    const crossUnit_ = crossUnit;
    const movingSource_ = movingSource;
    const movingMuscle_ = movingMuscle;
    const movingBody_ = movingBody;
    const movingDirection_ = movingDirection;
    const lengths_ = lengths;
    const first_ = first;
    const capacity_ = capacity;
    const movingIndex_ = movingIndex;
    const movingLocal_ = movingLocal;
    const q = lastQ;
    const poses = lastPoses;
    movingFunctions.evaluate(q, movingLocal, movingRate);
    let nc = 0;
    let nm = 0;
    for (let m = 0; m < nMuscles; m++) {
      const start = first_[m]!;
      let length = 0;
      // The previous active point: source index (-1: none yet), kind, body, local location; its offset from
      // the body origin and its location in ground once placed (placed: whether they are).
      let ps = -1;
      let pk = FIXED;
      let pb = -2;
      let lx = 0;
      let ly = 0;
      let lz = 0;
      let placed = false;
      let sx = 0;
      let sy = 0;
      let sz = 0;
      let qx = 0;
      let qy = 0;
      let qz = 0;
      // The unit vector of the segment ending at the previous point when that one is placed (0 if none).
      let ux = 0;
      let uy = 0;
      let uz = 0;
      for (let s = start, end = start + capacity_[m]!; s < end; s++) {
        let x: number;
        let y: number;
        let z: number;
        const k = kind_[s]!;
        if (k === MOVING) {
          const j = 3 * movingIndex_[s]!;
          x = movingLocal_[j]!;
          y = movingLocal_[j + 1]!;
          z = movingLocal_[j + 2]!;
        } else {
          if (k === CONDITIONAL) {
            const v = q[conditionCoordinate_[s]!]!;
            if (!(v >= conditionLo_[s]! && v <= conditionHi_[s]!)) continue;
          }
          x = fixedLocal_[3 * s]!;
          y = fixedLocal_[3 * s + 1]!;
          z = fixedLocal_[3 * s + 2]!;
        }
        const b = sourceBody_[s]!;
        if (ps >= 0 && b === pb && k !== MOVING && pk !== MOVING) {
          // Both ends still in one body: a constant length.
          length += ps === s - 1 ? restLength_[s]! : localDistance(ps, s);
          ps = s;
          pk = k;
          lx = x;
          ly = y;
          lz = z;
          placed = false;
          continue;
        }
        // This point in ground (and the previous one, if it was not placed yet).
        let rx = x;
        let ry = y;
        let rz = z;
        let px = x;
        let py = y;
        let pz = z;
        if (b >= 0) {
          const r = 9 * b;
          const t = POSE_STRIDE * b;
          rx = rotations_[r]! * x + rotations_[r + 1]! * y + rotations_[r + 2]! * z;
          ry = rotations_[r + 3]! * x + rotations_[r + 4]! * y + rotations_[r + 5]! * z;
          rz = rotations_[r + 6]! * x + rotations_[r + 7]! * y + rotations_[r + 8]! * z;
          px = rx + poses[t]!;
          py = ry + poses[t + 1]!;
          pz = rz + poses[t + 2]!;
        }
        let vx = 0;
        let vy = 0;
        let vz = 0;
        if (ps >= 0) {
          if (!placed) {
            sx = lx;
            sy = ly;
            sz = lz;
            qx = lx;
            qy = ly;
            qz = lz;
            if (pb >= 0) {
              const r = 9 * pb;
              const t = POSE_STRIDE * pb;
              sx = rotations_[r]! * lx + rotations_[r + 1]! * ly + rotations_[r + 2]! * lz;
              sy = rotations_[r + 3]! * lx + rotations_[r + 4]! * ly + rotations_[r + 5]! * lz;
              sz = rotations_[r + 6]! * lx + rotations_[r + 7]! * ly + rotations_[r + 8]! * lz;
              qx = sx + poses[t]!;
              qy = sy + poses[t + 1]!;
              qz = sz + poses[t + 2]!;
            }
            // The segment before it is within one body: its unit is not needed (no moving point there).
            ux = 0;
            uy = 0;
            uz = 0;
          }
          const dx = px - qx;
          const dy = py - qy;
          const dz = pz - qz;
          const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
          length += len;
          if (len > 0) {
            const inv = 1 / len;
            vx = dx * inv;
            vy = dy * inv;
            vz = dz * inv;
          }
          if (b !== pb) {
            crossMuscle_[nc] = m;
            crossA_[nc] = pb;
            crossB_[nc] = b;
            setTriple(crossOffsetA_, nc, sx, sy, sz);
            setTriple(crossOffsetB_, nc, rx, ry, rz);
            setTriple(crossUnit_, nc, vx, vy, vz);
            nc++;
          }
          if (pk === MOVING) setTriple(movingDirection_, nm - 1, 0 - ux + vx, 0 - uy + vy, 0 - uz + vz);
        }
        if (k === MOVING) {
          movingSource_[nm] = s;
          movingMuscle_[nm] = m;
          movingBody_[nm] = b;
          nm++;
        }
        ps = s;
        pk = k;
        pb = b;
        lx = x;
        ly = y;
        lz = z;
        placed = true;
        sx = rx;
        sy = ry;
        sz = rz;
        qx = px;
        qy = py;
        qz = pz;
        ux = vx;
        uy = vy;
        uz = vz;
      }
      if (pk === MOVING && ps >= 0) setTriple(movingDirection_, nm - 1, 0 - ux, 0 - uy, 0 - uz);
      lengths_[m] = length;
    }
    crossings = nc;
    movingCount = nm;
  }

  function updateSpeeds(bodyVelocities: Float64Array, qdot: Float64Array): void {
    if (!updated) throw new Error('compilePaths: updateSpeeds before update');
    freshPoints();
    const poses = lastPoses;
    for (let m = 0; m < nMuscles; m++) {
      const start = first[m]!;
      let speed = 0;
      for (let slot = start, end = start + count[m]!; slot < end; slot++) {
        const b = pointBody[slot]!;
        if (b < 0) continue;
        const o = 3 * slot;
        const k = POSE_STRIDE * b;
        const w = VELOCITY_STRIDE * b;
        // v = v_origin + ω x (P - origin) + R * (velocity of the point in its body)
        const rx = points[o]! - poses[k]!;
        const ry = points[o + 1]! - poses[k + 1]!;
        const rz = points[o + 2]! - poses[k + 2]!;
        const wx = bodyVelocities[w + 3]!;
        const wy = bodyVelocities[w + 4]!;
        const wz = bodyVelocities[w + 5]!;
        let vx = bodyVelocities[w]! + wy * rz - wz * ry;
        let vy = bodyVelocities[w + 1]! + wz * rx - wx * rz;
        let vz = bodyVelocities[w + 2]! + wx * ry - wy * rx;
        const s = start + pointIndex[slot]!;
        if (kind[s] === MOVING) {
          // d(location)/dt in the body: the slopes the last pass evaluated at these coordinates, times qdot
          // (CompiledPoint.localVelocity's product, with the same bits).
          const j = 3 * movingIndex[s]!;
          rotateInto(
            poses[k + 3]!,
            poses[k + 4]!,
            poses[k + 5]!,
            poses[k + 6]!,
            movingRate[j]! * qdot[movingArgument[j]!]!,
            movingRate[j + 1]! * qdot[movingArgument[j + 1]!]!,
            movingRate[j + 2]! * qdot[movingArgument[j + 2]!]!,
            moved,
            0,
          );
          vx += moved[0]!;
          vy += moved[1]!;
          vz += moved[2]!;
        }
        speed -= directions[o]! * vx + directions[o + 1]! * vy + directions[o + 2]! * vz;
      }
      speeds[m] = speed;
    }
  }

  /** Over the crossings only: the segment from A's end to B's, unit u, pulls A by +t u and B by -t u. */
  function accumulateWrenches(tensions: Float64Array, out: Float64Array): void {
    if (!updated) throw new Error('compilePaths: accumulateWrenches before update');
    out.fill(0);
    for (let i = 0; i < crossings; i++) {
      const t = tensions[crossMuscle[i]!]!;
      if (t === 0) continue;
      const o = 3 * i;
      const fx = t * crossUnit[o]!;
      const fy = t * crossUnit[o + 1]!;
      const fz = t * crossUnit[o + 2]!;
      const a = crossA[i]!;
      if (a >= 0) {
        const f = WRENCH_STRIDE * a;
        const rx = crossOffsetA[o]!;
        const ry = crossOffsetA[o + 1]!;
        const rz = crossOffsetA[o + 2]!;
        out[f] = out[f]! + fx;
        out[f + 1] = out[f + 1]! + fy;
        out[f + 2] = out[f + 2]! + fz;
        out[f + 3] = out[f + 3]! + (ry * fz - rz * fy);
        out[f + 4] = out[f + 4]! + (rz * fx - rx * fz);
        out[f + 5] = out[f + 5]! + (rx * fy - ry * fx);
      }
      const b = crossB[i]!;
      if (b >= 0) {
        const f = WRENCH_STRIDE * b;
        const rx = crossOffsetB[o]!;
        const ry = crossOffsetB[o + 1]!;
        const rz = crossOffsetB[o + 2]!;
        out[f] = out[f]! - fx;
        out[f + 1] = out[f + 1]! - fy;
        out[f + 2] = out[f + 2]! - fz;
        out[f + 3] = out[f + 3]! - (ry * fz - rz * fy);
        out[f + 4] = out[f + 4]! - (rz * fx - rx * fz);
        out[f + 5] = out[f + 5]! - (rx * fy - ry * fx);
      }
    }
  }

  /**
   * Moving points slide in their bodies as their coordinates change: (dP/dq in ground) . (force on P) on each
   * such coordinate, as OpenSim's GeometryPath::addInEquivalentForces adds it (without it the quadriceps lose
   * the moment arm of their moving insertion).
   */
  function accumulateGeneralizedForces(tensions: Float64Array, out: Float64Array): void {
    if (!updated) throw new Error('compilePaths: accumulateGeneralizedForces before update');
    out.fill(0);
    for (let i = 0; i < movingCount; i++) {
      const t = tensions[movingMuscle[i]!]!;
      if (t === 0) continue;
      const s = movingSource[i]!;
      const mi = 3 * movingIndex[s]!;
      const b = movingBody[i]!;
      const o = 3 * i;
      const dx = movingDirection[o]!;
      const dy = movingDirection[o + 1]!;
      const dz = movingDirection[o + 2]!;
      for (let j = 3 * s; j < 3 * s + 3; j++) {
        const c = movingCoordinates[j]!;
        if (c < 0) break;
        // d(location in the body)/dq_c: each component's slope if it follows c (CompiledPoint.localRate).
        let gx = movingArgument[mi] === c ? movingRate[mi]! : 0;
        let gy = movingArgument[mi + 1] === c ? movingRate[mi + 1]! : 0;
        let gz = movingArgument[mi + 2] === c ? movingRate[mi + 2]! : 0;
        if (b >= 0) {
          // dP/dq in ground = R_body * d(local)/dq, by the body's quaternion.
          const k = POSE_STRIDE * b;
          rotateInto(
            lastPoses[k + 3]!,
            lastPoses[k + 4]!,
            lastPoses[k + 5]!,
            lastPoses[k + 6]!,
            gx,
            gy,
            gz,
            moved,
            0,
          );
          gx = moved[0]!;
          gy = moved[1]!;
          gz = moved[2]!;
        }
        out[c] = out[c]! + t * (gx * dx + gy * dy + gz * dz);
      }
    }
  }

  return {
    muscles: model.muscles.map((m) => m.name),
    bodyOrder: [...bodyOrder],
    coordinateOrder: [...coordinateOrder],
    first,
    capacity,
    get count() {
      freshPoints();
      return count;
    },
    get points() {
      freshPoints();
      return points;
    },
    get pointBody() {
      freshPoints();
      return pointBody;
    },
    get pointIndex() {
      freshPoints();
      return pointIndex;
    },
    get directions() {
      freshPoints();
      return directions;
    },
    lengths,
    speeds,
    update,
    updateLengths,
    updateSpeeds,
    accumulateWrenches,
    accumulateGeneralizedForces,
  };
}

function setTriple(a: Float64Array, i: number, x: number, y: number, z: number): void {
  a[3 * i] = x;
  a[3 * i + 1] = y;
  a[3 * i + 2] = z;
}
