// A CustomJoint's SpatialTransform, as Simbody's FunctionBased mobilizer evaluates it (OpenSim 4.6 passes
// rotation1..3 and translation1..3 to MobilizedBody::FunctionBased in file order):
//   R_FM = R(a1, f1(q)) * R(a2, f2(q)) * R(a3, f3(q))   (each axis in the frame rotated by the ones before:
//                                                       a body-fixed sequence)
//   p_FM = f4(q) a4 + f5(q) a5 + f6(q) a6               (all in the parent offset frame F)
// Simbody normalises every axis. OpenSim only re-derives (orthogonalises) axes of old files that give fewer
// than three; gait2392 gives all six, and its unused ones carry Constant 0, so they never move anything.
// Checked against OpenSim 4.6 in tests/model/kinematics.
//
// The other joints are Simbody mobilizers (OpenSim 4.6 PinJoint.cpp etc. createMobilizedBody<MobilizedBody::X>),
// and each is that same composition with fixed axes, the coordinates in the mobilizer's order (Simbody's
// MobilizedBody_*.h): Pin rotates about z; Slider translates along x; Universal rotates about x, then the new y;
// Gimbal and Ball rotate about x, y, z body-fixed (OpenSim's Model::initSystem sets Simbody's Euler-angle option,
// so a Ball's q are those angles, not a quaternion); Planar rotates about z and translates along x and y of F;
// Free is Ball's rotation and a translation along F's x, y, z; Weld does not move.
// Ball's and Free's rotational generalized speeds u are not the angles' rates: they are the angular velocity
// w_FM in F (Simbody MobilizedBody_Ball.h, _Free.h), and OpenSim's moment arm is a generalized force per unit
// tension along u; `jointSpeedRates` gives that motion.
import { compileFunction } from '../function/compile.ts';
import type { ScalarFunction } from '../function/scalarFunction.ts';
import type { Mat3 } from '../math/mat3.ts';
import * as m3 from '../math/mat3.ts';
import { fromFrame, type Transform } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { addScaled, fromTuple, normalize, vec3, ZERO } from '../math/vec3.ts';
import {
  type AnyJoint,
  AXIS_NAMES,
  isConstantFunction,
  isCustomJoint,
  type Joint,
  type MobilizerJoint,
} from '../schema.ts';
import {
  ellipsoidJoint,
  type SurfaceJoint,
  scapulothoracicJoint,
  surfaceRates,
  surfaceTransform,
} from './surfaceJoint.ts';

export interface CompiledJoint {
  readonly name: string;
  readonly parent: string;
  readonly child: string;
  /** Parent offset frame F in the parent body. */
  readonly parentOffset: Transform;
  /** Child offset frame M in the child body. */
  readonly childOffset: Transform;
  /** Unit axes: 0..2 rotations, 3..5 translations. */
  readonly axes: readonly Vec3[];
  readonly functions: readonly ScalarFunction[];
  /** Index (into the model's coordinates) each axis function takes, or -1 for a constant axis. */
  readonly coordinates: readonly number[];
  /** Ball and Free: the rotation coordinates' speeds are w_FM in F, not the angles' rates. */
  readonly angularVelocitySpeeds: boolean;
  /**
   * EllipsoidJoint and ScapulothoracicJoint (surfaceJoint.ts): X_FM is the surface joint's of the coordinates
   * listed first in `coordinates` (axes and functions unused), or null for every other joint.
   */
  readonly surface: SurfaceJoint | null;
}

export function compileJoint(joint: AnyJoint, coordinateIndex: (name: string) => number): CompiledJoint {
  if (!isCustomJoint(joint) && (joint.type === 'EllipsoidJoint' || joint.type === 'ScapulothoracicJoint')) {
    const r = fromTuple(joint.radii!);
    const surface =
      joint.type === 'EllipsoidJoint'
        ? ellipsoidJoint(r)
        : scapulothoracicJoint(r, joint.wingingOrigin ?? [0, 0], joint.wingingDirection ?? 0);
    const own = joint.coordinates.map(coordinateIndex);
    const unit = [vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)];
    return {
      ...placement(joint),
      axes: [0, 1, 2, 0, 1, 2].map((i) => unit[i]!),
      functions: [0, 1, 2, 3, 4, 5].map(() => compileFunction({ type: 'linear', coefficients: [1, 0] })),
      coordinates: [0, 1, 2, 3, 4, 5].map((i) => own[i] ?? -1),
      angularVelocitySpeeds: true,
      surface,
    };
  }
  return isCustomJoint(joint)
    ? compileCustomJoint(joint, coordinateIndex)
    : compileCustomJoint(
        asSpatialTransform(joint as MobilizerJoint & { type: AxisMobilizer }),
        coordinateIndex,
        joint.type === 'BallJoint' || joint.type === 'FreeJoint',
      );
}

const X: [number, number, number] = [1, 0, 0];
const Y: [number, number, number] = [0, 1, 0];
const Z: [number, number, number] = [0, 0, 1];

/**
 * The mobilizer joint as a SpatialTransform: per axis (rotation1..3, translation1..3) its direction and the index
 * of the joint's coordinate it takes (identity function), or none (constant 0).
 */
/** The mobilizer joints a SpatialTransform expresses (the surface joints move by surfaceJoint.ts). */
type AxisMobilizer = Exclude<MobilizerJoint['type'], 'EllipsoidJoint' | 'ScapulothoracicJoint'>;

const MOBILIZER_AXES: Readonly<Record<AxisMobilizer, readonly [Vec3Tuple, number][]>> = {
  WeldJoint: [
    [X, -1],
    [Y, -1],
    [Z, -1],
    [X, -1],
    [Y, -1],
    [Z, -1],
  ],
  PinJoint: [
    [Z, 0],
    [X, -1],
    [Y, -1],
    [X, -1],
    [Y, -1],
    [Z, -1],
  ],
  SliderJoint: [
    [X, -1],
    [Y, -1],
    [Z, -1],
    [X, 0],
    [Y, -1],
    [Z, -1],
  ],
  UniversalJoint: [
    [X, 0],
    [Y, 1],
    [Z, -1],
    [X, -1],
    [Y, -1],
    [Z, -1],
  ],
  GimbalJoint: [
    [X, 0],
    [Y, 1],
    [Z, 2],
    [X, -1],
    [Y, -1],
    [Z, -1],
  ],
  BallJoint: [
    [X, 0],
    [Y, 1],
    [Z, 2],
    [X, -1],
    [Y, -1],
    [Z, -1],
  ],
  PlanarJoint: [
    [Z, 0],
    [X, -1],
    [Y, -1],
    [X, 1],
    [Y, 2],
    [Z, -1],
  ],
  FreeJoint: [
    [X, 0],
    [Y, 1],
    [Z, 2],
    [X, 3],
    [Y, 4],
    [Z, 5],
  ],
};
type Vec3Tuple = [number, number, number];

function asSpatialTransform(joint: MobilizerJoint & { type: AxisMobilizer }): Joint {
  return {
    name: joint.name,
    type: 'CustomJoint',
    parent: joint.parent,
    child: joint.child,
    parentFrame: joint.parentFrame,
    childFrame: joint.childFrame,
    spatialTransform: MOBILIZER_AXES[joint.type].map(([axis, k], i) => ({
      name: AXIS_NAMES[i]!,
      axis,
      coordinates: k < 0 ? [] : [joint.coordinates[k]!],
      function: k < 0 ? { type: 'constant', value: 0 } : { type: 'linear', coefficients: [1, 0] },
    })),
  };
}

/** A joint's name, bodies and offset frames, as every compiled joint carries them. */
function placement(
  joint: AnyJoint,
): Pick<CompiledJoint, 'name' | 'parent' | 'child' | 'parentOffset' | 'childOffset'> {
  return {
    name: joint.name,
    parent: joint.parent,
    child: joint.child,
    parentOffset: fromFrame(joint.parentFrame),
    childOffset: fromFrame(joint.childFrame),
  };
}

function compileCustomJoint(
  joint: Joint,
  coordinateIndex: (name: string) => number,
  angularVelocitySpeeds = false,
): CompiledJoint {
  const axes = joint.spatialTransform.map((a) => normalize(fromTuple(a.axis)));
  const functions = joint.spatialTransform.map((a) => compileFunction(a.function));
  const coordinates = joint.spatialTransform.map((a) => {
    if (a.coordinates.length > 1) {
      throw new Error(`joint ${joint.name} ${a.name}: functions of several coordinates are not supported`);
    }
    const c = a.coordinates[0];
    if (c === undefined) {
      if (!isConstantFunction(a.function))
        throw new Error(`joint ${joint.name} ${a.name}: a function of nothing`);
      return -1;
    }
    return coordinateIndex(c);
  });
  return {
    ...placement(joint),
    axes,
    functions,
    coordinates,
    angularVelocitySpeeds,
    surface: null,
  };
}

/** A surface joint's coordinates' values (three, or four with the winging). */
function surfaceAngles(j: CompiledJoint, q: ArrayLike<number>): number[] {
  const out: number[] = [];
  for (const c of j.coordinates) if (c >= 0) out.push(q[c]!);
  return out;
}

function axisValue(j: CompiledJoint, i: number, q: ArrayLike<number>): number {
  const c = j.coordinates[i]!;
  return j.functions[i]!.value(c < 0 ? 0 : q[c]!);
}

/** d f_i / d q_c: nonzero only when axis i is driven by coordinate c. */
function axisRate(j: CompiledJoint, i: number, q: ArrayLike<number>, c: number): number {
  return j.coordinates[i] === c ? j.functions[i]!.derivative(q[c]!) : 0;
}

/** X_FM: the child offset frame M in the parent offset frame F. */
export function jointTransform(j: CompiledJoint, q: ArrayLike<number>): Transform {
  if (j.surface !== null) return surfaceTransform(j.surface, surfaceAngles(j, q));
  let rotation: Mat3 = m3.IDENTITY;
  for (let i = 0; i < 3; i++) {
    rotation = m3.multiply(rotation, m3.fromAxisAngle(j.axes[i]!, axisValue(j, i, q)));
  }
  let translation: Vec3 = ZERO;
  for (let i = 3; i < 6; i++) translation = addScaled(translation, j.axes[i]!, axisValue(j, i, q));
  return { rotation, translation };
}

/**
 * M's motion in F per unit rate of coordinate c: angular velocity (sum over the rotation axes of f_i' times
 * the axis carried by the rotations before it) and the velocity of M's origin, both expressed in F.
 */
export function jointRates(
  j: CompiledJoint,
  q: ArrayLike<number>,
  c: number,
): { angular: Vec3; linear: Vec3 } {
  if (j.surface !== null) return surfaceMotion(j, q, c, false);
  let angular: Vec3 = ZERO;
  let before: Mat3 = m3.IDENTITY;
  for (let i = 0; i < 3; i++) {
    const rate = axisRate(j, i, q, c);
    if (rate !== 0) angular = addScaled(angular, m3.apply(before, j.axes[i]!), rate);
    before = m3.multiply(before, m3.fromAxisAngle(j.axes[i]!, axisValue(j, i, q)));
  }
  let linear: Vec3 = ZERO;
  for (let i = 3; i < 6; i++) linear = addScaled(linear, j.axes[i]!, axisRate(j, i, q, c));
  return { angular, linear };
}

// jointRatesInto's and jointTransformInto's rotations: the one so far, the next axis's, their product.
const before = new Float64Array(9);
const turn = new Float64Array(9);
const product = new Float64Array(9);

/** before = before * fromAxisAngle(axis i, f_i(q)): m3.multiply and m3.fromAxisAngle's operations, no objects. */
function turnBefore(j: CompiledJoint, i: number, q: ArrayLike<number>): void {
  const a = j.axes[i]!;
  // vec3.normalize: scale by 1 / norm.
  const k = 1 / Math.sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  m3.axisAngleInto(a.x * k, a.y * k, a.z * k, axisValue(j, i, q), turn, 0);
  m3.multiplyInto(before, 0, turn, 0, product, 0);
  before.set(product);
}

/**
 * jointRates(j, q, c) into out[o..o+5] (angular, then linear): the same operations in the same order (so the
 * same doubles), without its objects.
 */
export function jointRatesInto(
  j: CompiledJoint,
  q: ArrayLike<number>,
  c: number,
  out: Float64Array,
  o: number,
): void {
  if (j.surface !== null) {
    const m = surfaceMotion(j, q, c, false);
    out[o] = m.angular.x;
    out[o + 1] = m.angular.y;
    out[o + 2] = m.angular.z;
    out[o + 3] = m.linear.x;
    out[o + 4] = m.linear.y;
    out[o + 5] = m.linear.z;
    return;
  }
  let wx = 0;
  let wy = 0;
  let wz = 0;
  before.set(m3.IDENTITY);
  for (let i = 0; i < 3; i++) {
    const rate = axisRate(j, i, q, c);
    if (rate !== 0) {
      const a = j.axes[i]!;
      wx = wx + (before[0]! * a.x + before[1]! * a.y + before[2]! * a.z) * rate;
      wy = wy + (before[3]! * a.x + before[4]! * a.y + before[5]! * a.z) * rate;
      wz = wz + (before[6]! * a.x + before[7]! * a.y + before[8]! * a.z) * rate;
    }
    // The rotation after the last axis is not needed.
    if (i < 2) turnBefore(j, i, q);
  }
  let vx = 0;
  let vy = 0;
  let vz = 0;
  for (let i = 3; i < 6; i++) {
    const a = j.axes[i]!;
    const rate = axisRate(j, i, q, c);
    vx = vx + a.x * rate;
    vy = vy + a.y * rate;
    vz = vz + a.z * rate;
  }
  out[o] = wx;
  out[o + 1] = wy;
  out[o + 2] = wz;
  out[o + 3] = vx;
  out[o + 4] = vy;
  out[o + 5] = vz;
}

/**
 * jointTransform(j, q) into out[o..o+11] (rotation row-major, then translation): the same operations in the
 * same order, without its objects.
 */
export function jointTransformInto(
  j: CompiledJoint,
  q: ArrayLike<number>,
  out: Float64Array,
  o: number,
): void {
  if (j.surface !== null) {
    const t = jointTransform(j, q);
    out.set(t.rotation, o);
    out[o + 9] = t.translation.x;
    out[o + 10] = t.translation.y;
    out[o + 11] = t.translation.z;
    return;
  }
  before.set(m3.IDENTITY);
  for (let i = 0; i < 3; i++) turnBefore(j, i, q);
  out.set(before, o);
  let tx = 0;
  let ty = 0;
  let tz = 0;
  for (let i = 3; i < 6; i++) {
    const a = j.axes[i]!;
    const v = axisValue(j, i, q);
    tx = tx + a.x * v;
    ty = ty + a.y * v;
    tz = tz + a.z * v;
  }
  out[o + 9] = tx;
  out[o + 10] = ty;
  out[o + 11] = tz;
}

/**
 * M's motion in F per unit generalized speed of coordinate c (OpenSim's Coordinate speed): jointRates, except
 * for a Ball's or Free's rotation coordinates, whose speed is w_FM along F's axis (M's origin stays put).
 */
export function jointSpeedRates(
  j: CompiledJoint,
  q: ArrayLike<number>,
  c: number,
): { angular: Vec3; linear: Vec3 } {
  if (j.surface !== null) return surfaceMotion(j, q, c, true);
  if (j.angularVelocitySpeeds) {
    for (let i = 0; i < 3; i++)
      if (j.coordinates[i] === c) return { angular: j.axes[i]!, linear: vec3(0, 0, 0) };
  }
  return jointRates(j, q, c);
}

/** A surface joint's motion per unit rate (or speed) of coordinate c; none where the joint does not use c. */
function surfaceMotion(
  j: CompiledJoint,
  q: ArrayLike<number>,
  c: number,
  perSpeed: boolean,
): { angular: Vec3; linear: Vec3 } {
  const k = j.coordinates.indexOf(c);
  if (k < 0) return { angular: ZERO, linear: ZERO };
  return surfaceRates(j.surface!, surfaceAngles(j, q), k, perSpeed);
}

/** Whether coordinate c drives any axis of the joint. */
export function jointUses(j: CompiledJoint, c: number): boolean {
  return j.coordinates.includes(c);
}
