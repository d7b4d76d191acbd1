// The bodies of a state OpenSim recorded (the force and contact fixtures' `bodies`: each body's origin, rotation
// row-major, and angular and origin velocity, in ground) into the pose and velocity arrays the forces read.
import { POSE_STRIDE, VELOCITY_STRIDE } from '../../src/model/kinematics/layout.ts';
import { fromMat3Into } from '../../src/model/math/quat.ts';

/** One body as OpenSim reported it: origin p, rotation R (row-major), angular velocity w, origin velocity v. */
export interface BodyAt {
  p: number[];
  R: number[];
  w: number[];
  v: number[];
}

/** A state OpenSim recorded: its bodies, and each force's getRecordValues by getRecordLabels. */
export interface RecordedState {
  bodies: Record<string, BodyAt>;
  forces: Record<string, Record<string, number>>;
}

/**
 * The named bodies' poses (POSE_STRIDE, in `names` order) and, given a velocity array, velocities
 * (VELOCITY_STRIDE: the origin's, then the angular velocity) from OpenSim's record of them.
 */
export function bodyStatesInto(
  names: readonly string[],
  bodies: Readonly<Record<string, Pick<BodyAt, 'p' | 'R'> & Partial<BodyAt>>>,
  poses: Float64Array,
  velocities?: Float64Array,
): void {
  names.forEach((n, i) => {
    const b = bodies[n]!;
    poses.set(b.p, POSE_STRIDE * i);
    fromMat3Into(b.R, 0, poses, POSE_STRIDE * i + 3);
    if (velocities) {
      velocities.set(b.v!, VELOCITY_STRIDE * i);
      velocities.set(b.w!, VELOCITY_STRIDE * i + 3);
    }
  });
}
