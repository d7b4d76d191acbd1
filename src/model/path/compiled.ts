// Every muscle's path compiled for the physics step: allocation-free updates from body poses that come from
// the physics engine (not from forward kinematics). Uses the same point evaluation (CompiledPoint) and
// polyline code as the readable API in geometry.ts.
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import { quatToMatrix, rotateInto } from '../math/quat.ts';
import type { Model } from '../schema.ts';
import { CompiledPoint } from './point.ts';

export { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE };

// Point kinds in the per-step loop.
const FIXED = 0;
const CONDITIONAL = 1;
const MOVING = 2;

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
   * Lengthening speeds at the last update()'s configuration from body velocities and coordinate speeds
   * (these only matter for moving points): dL/dt = -sum over points of direction . velocity.
   */
  updateSpeeds(bodyVelocities: Float64Array, qdot: Float64Array): void;
  /**
   * Sums tension[m] * directions over every active point into one force and one torque (about the body
   * frame's origin, from the last update's poses) per body, all in ground; overwrites `out`.
   */
  accumulateWrenches(tensions: Float64Array, out: Float64Array): void;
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
  const kind = Uint8Array.from(compiled, (p) =>
    p.moves ? MOVING : p.ownCoordinates().length > 0 ? CONDITIONAL : FIXED,
  );
  const conditionCoordinate = Int32Array.from(compiled, (p) =>
    p.moves ? -1 : (p.ownCoordinates()[0] ?? -1),
  );
  const conditionLo = Float64Array.from(compiled, (p) => p.lo);
  const conditionHi = Float64Array.from(compiled, (p) => p.hi);
  const fixedLocal = new Float64Array(3 * nSlots);
  const noCoordinates = new Float64Array(coordinateOrder.length);
  compiled.forEach((p, s) => {
    if (!p.moves) p.local(noCoordinates, fixedLocal, 3 * s);
  });

  const count = new Int32Array(nMuscles);
  const points = new Float64Array(3 * nSlots);
  const pointBody = new Int32Array(nSlots);
  const pointIndex = new Int32Array(nSlots);
  const directions = new Float64Array(3 * nSlots);
  const lengths = new Float64Array(nMuscles);
  const speeds = new Float64Array(nMuscles);
  // Copies of the last update's inputs, for updateSpeeds and accumulateWrenches.
  const lastPoses = new Float64Array(POSE_STRIDE * bodyOrder.length);
  const lastQ = new Float64Array(coordinateOrder.length);
  let updated = false;
  // Each body's rotation matrix (row-major), from its quaternion once per update.
  const rotations = new Float64Array(9 * bodyOrder.length);
  const local = new Float64Array(3);
  const moved = new Float64Array(3);

  /**
   * The hot loop of the physics step's muscle half (322 points for gait2392), written flat and load-lean:
   * points, counts, and the polyline's length and directions in one pass, the current body's transform and
   * the previous point and segment held in locals, each direction written once. The arithmetic and its order
   * are segments.ts's polyline's (so the readable API and this agree bit for bit): a point's direction is
   * (0 - unit of the segment before) + unit of the segment after, a zero-length segment adding nothing.
   */
  function update(bodyPoses: Float64Array, q: Float64Array): void {
    if (bodyPoses.length < lastPoses.length || q.length < lastQ.length) {
      throw new Error(
        `compilePaths: update needs ${lastPoses.length} pose and ${lastQ.length} coordinate values`,
      );
    }
    for (let b = 0, nb = bodyOrder.length; b < nb; b++)
      quatToMatrix(bodyPoses, POSE_STRIDE * b + 3, rotations, 9 * b);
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
    for (let m = 0; m < nMuscles; m++) {
      const start = first[m]!;
      let slot = start;
      let length = 0;
      // The previous point, and the unit vector of the segment ending there (0 if none or zero-length).
      let qx = 0;
      let qy = 0;
      let qz = 0;
      let ux = 0;
      let uy = 0;
      let uz = 0;
      for (let s = start, end = start + capacity[m]!; s < end; s++) {
        let x: number;
        let y: number;
        let z: number;
        const k = kind[s]!;
        if (k === MOVING) {
          compiled[s]!.local(q, local, 0);
          x = local[0]!;
          y = local[1]!;
          z = local[2]!;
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
            ox = bodyPoses[t]!;
            oy = bodyPoses[t + 1]!;
            oz = bodyPoses[t + 2]!;
          }
          px = r0 * x + r1 * y + r2 * z + ox;
          py = r3 * x + r4 * y + r5 * z + oy;
          pz = r6 * x + r7 * y + r8 * z + oz;
        }
        const o = 3 * slot;
        points[o] = px;
        points[o + 1] = py;
        points[o + 2] = pz;
        if (slot > start) {
          // The segment from the previous point: each end pulled toward the other.
          const dx = px - qx;
          const dy = py - qy;
          const dz = pz - qz;
          const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
          length += len;
          let vx = 0;
          let vy = 0;
          let vz = 0;
          if (len > 0) {
            const inv = 1 / len;
            vx = dx * inv;
            vy = dy * inv;
            vz = dz * inv;
          }
          // The previous point is complete: pulled back along the segment before, on along this one.
          directions[o - 3] = 0 - ux + vx;
          directions[o - 2] = 0 - uy + vy;
          directions[o - 1] = 0 - uz + vz;
          ux = vx;
          uy = vy;
          uz = vz;
        }
        qx = px;
        qy = py;
        qz = pz;
        pointBody[slot] = b;
        pointIndex[slot] = s - start;
        slot++;
      }
      if (slot > start) {
        const o = 3 * (slot - 1);
        directions[o] = 0 - ux;
        directions[o + 1] = 0 - uy;
        directions[o + 2] = 0 - uz;
      }
      count[m] = slot - start;
      lengths[m] = length;
    }
    // Plain loops: subarray() would allocate a view every step.
    for (let i = 0; i < lastPoses.length; i++) lastPoses[i] = bodyPoses[i]!;
    for (let i = 0; i < lastQ.length; i++) lastQ[i] = q[i]!;
    updated = true;
  }

  function updateSpeeds(bodyVelocities: Float64Array, qdot: Float64Array): void {
    if (!updated) throw new Error('compilePaths: updateSpeeds before update');
    const poses = lastPoses;
    const q = lastQ;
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
        const p = compiled[start + pointIndex[slot]!]!;
        if (p.moves) {
          p.localVelocity(q, qdot, local, 0);
          rotateInto(
            poses[k + 3]!,
            poses[k + 4]!,
            poses[k + 5]!,
            poses[k + 6]!,
            local[0]!,
            local[1]!,
            local[2]!,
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

  function accumulateWrenches(tensions: Float64Array, out: Float64Array): void {
    if (!updated) throw new Error('compilePaths: accumulateWrenches before update');
    const poses = lastPoses;
    out.fill(0);
    for (let m = 0; m < nMuscles; m++) {
      const t = tensions[m]!;
      if (t === 0) continue;
      const start = first[m]!;
      for (let slot = start, end = start + count[m]!; slot < end; slot++) {
        const b = pointBody[slot]!;
        if (b < 0) continue;
        const o = 3 * slot;
        const k = POSE_STRIDE * b;
        const f = WRENCH_STRIDE * b;
        const fx = t * directions[o]!;
        const fy = t * directions[o + 1]!;
        const fz = t * directions[o + 2]!;
        const rx = points[o]! - poses[k]!;
        const ry = points[o + 1]! - poses[k + 1]!;
        const rz = points[o + 2]! - poses[k + 2]!;
        out[f] = out[f]! + fx;
        out[f + 1] = out[f + 1]! + fy;
        out[f + 2] = out[f + 2]! + fz;
        out[f + 3] = out[f + 3]! + ry * fz - rz * fy;
        out[f + 4] = out[f + 4]! + rz * fx - rx * fz;
        out[f + 5] = out[f + 5]! + rx * fy - ry * fx;
      }
    }
  }

  return {
    muscles: model.muscles.map((m) => m.name),
    bodyOrder: [...bodyOrder],
    coordinateOrder: [...coordinateOrder],
    first,
    capacity,
    count,
    points,
    pointBody,
    pointIndex,
    directions,
    lengths,
    speeds,
    update,
    updateSpeeds,
    accumulateWrenches,
  };
}
