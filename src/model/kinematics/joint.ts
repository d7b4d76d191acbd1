// A CustomJoint's SpatialTransform, as Simbody's FunctionBased mobilizer evaluates it (OpenSim 4.6 passes
// rotation1..3 and translation1..3 to MobilizedBody::FunctionBased in file order):
//   R_FM = R(a1, f1(q)) * R(a2, f2(q)) * R(a3, f3(q))   (each axis in the frame rotated by the ones before:
//                                                       a body-fixed sequence)
//   p_FM = f4(q) a4 + f5(q) a5 + f6(q) a6               (all in the parent offset frame F)
// Simbody normalises every axis. OpenSim only re-derives (orthogonalises) axes of old files that give fewer
// than three; gait2392 gives all six, and its unused ones carry Constant 0, so they never move anything.
// Checked against OpenSim 4.6 in tests/model/kinematics.
import { compileFunction } from '../function/compile.ts';
import type { ScalarFunction } from '../function/scalarFunction.ts';
import type { Mat3 } from '../math/mat3.ts';
import * as m3 from '../math/mat3.ts';
import { fromFrame, type Transform } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { addScaled, fromTuple, normalize, ZERO } from '../math/vec3.ts';
import type { Joint } from '../schema.ts';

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
}

export function compileJoint(joint: Joint, coordinateIndex: (name: string) => number): CompiledJoint {
  const axes = joint.spatialTransform.map((a) => normalize(fromTuple(a.axis)));
  const functions = joint.spatialTransform.map((a) => compileFunction(a.function));
  const coordinates = joint.spatialTransform.map((a) => {
    if (a.coordinates.length > 1) {
      throw new Error(`joint ${joint.name} ${a.name}: functions of several coordinates are not supported`);
    }
    const c = a.coordinates[0];
    if (c === undefined) {
      if (a.function.type !== 'constant')
        throw new Error(`joint ${joint.name} ${a.name}: a function of nothing`);
      return -1;
    }
    return coordinateIndex(c);
  });
  return {
    name: joint.name,
    parent: joint.parent,
    child: joint.child,
    parentOffset: fromFrame(joint.parentFrame),
    childOffset: fromFrame(joint.childFrame),
    axes,
    functions,
    coordinates,
  };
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

/** Whether coordinate c drives any axis of the joint. */
export function jointUses(j: CompiledJoint, c: number): boolean {
  return j.coordinates.includes(c);
}
