// gait2392's torso is one head-arms-trunk (HAT) body. The ragdoll splits it into trunk, head, two upper arms
// and two forearms (hand included) with de Leva's (1996) mass fractions, centres of mass and radii of gyration,
// lengths scaled to the model's legs, arms hanging at the sides. The trunk takes the rest of the mass, placed so
// the six parts keep the HAT's total mass and centre of mass exactly; its inertia is de Leva's trunk's (the
// HAT's own inertia is not kept: the arms now swing on their own).
import type { Vec3 } from '../math/vec3.ts';
import { vec3 } from '../math/vec3.ts';
import {
  FOREARM,
  HAND,
  HEAD,
  type Segment,
  SHANK_LENGTH,
  SHOULDER_IN_TORSO,
  THIGH_LENGTH,
  TRUNK,
  UPPER_ARM,
} from './anthropometry.ts';
import { combine, fromGyration, type MassProps, remainderCom } from './massProps.ts';

export interface UpperBodySplit {
  /** All in the torso frame (gait2392's torso body frame, origin at the lumbar joint), arms hanging. */
  readonly trunk: MassProps;
  readonly head: MassProps;
  readonly upperArm: { readonly r: MassProps; readonly l: MassProps };
  readonly forearm: { readonly r: MassProps; readonly l: MassProps };
  readonly neck: Vec3;
  readonly shoulder: { readonly r: Vec3; readonly l: Vec3 };
  readonly elbow: { readonly r: Vec3; readonly l: Vec3 };
  readonly wrist: { readonly r: Vec3; readonly l: Vec3 };
  /** de Leva lengths times this fit the model (ratio of the model's thigh + shank to de Leva's). */
  readonly lengthScale: number;
}

const HAT_PERCENT =
  HEAD.massPercent + TRUNK.massPercent + 2 * (UPPER_ARM.massPercent + FOREARM.massPercent + HAND.massPercent);

/**
 * @param hat the torso body's mass properties in its own frame
 * @param midHip the midpoint of the two hip joint centres, in the torso frame
 * @param legLength hip-to-knee plus knee-to-ankle joint centre distance of the model's leg (m)
 */
export function splitUpperBody(hat: MassProps, midHip: Vec3, legLength: number): UpperBodySplit {
  const s = legLength / (THIGH_LENGTH + SHANK_LENGTH);
  const x = hat.com.x;
  const massOf = (seg: Segment) => (hat.mass * seg.massPercent) / HAT_PERCENT;
  // A segment hanging along -y (or standing along +y for the head) from `top`, its com `frac` down.
  const along = (seg: Segment, top: Vec3, dir: 1 | -1, fromTop: number): MassProps => {
    const len = seg.length * s;
    return fromGyration(
      massOf(seg),
      vec3(top.x, top.y + dir * fromTop * len, top.z),
      seg.rSagittal * len,
      seg.rLongitudinal * len,
      seg.rTransverse * len,
    );
  };

  const neck = vec3(x, midHip.y + TRUNK.length * s, midHip.z);
  const headTop = vec3(x, neck.y + HEAD.length * s, neck.z);
  const head = along(HEAD, headTop, -1, HEAD.com);

  const side = (sign: 1 | -1) => {
    const shoulder = vec3(SHOULDER_IN_TORSO.x, SHOULDER_IN_TORSO.y, sign * SHOULDER_IN_TORSO.z);
    const upperArm = along(UPPER_ARM, shoulder, -1, UPPER_ARM.com);
    const elbow = vec3(shoulder.x, shoulder.y - UPPER_ARM.length * s, shoulder.z);
    const wrist = vec3(elbow.x, elbow.y - FOREARM.length * s, elbow.z);
    const forearm = combine([along(FOREARM, elbow, -1, FOREARM.com), along(HAND, wrist, -1, HAND.com)]);
    return { shoulder, elbow, wrist, upperArm, forearm };
  };
  const r = side(1);
  const l = side(-1);

  const parts = [head, r.upperArm, r.forearm, l.upperArm, l.forearm];
  const trunkMass = hat.mass - parts.reduce((sum, p) => sum + p.mass, 0);
  const trunkLen = TRUNK.length * s;
  const trunk = fromGyration(
    trunkMass,
    remainderCom(hat, parts),
    TRUNK.rSagittal * trunkLen,
    TRUNK.rLongitudinal * trunkLen,
    TRUNK.rTransverse * trunkLen,
  );
  return {
    trunk,
    head,
    upperArm: { r: r.upperArm, l: l.upperArm },
    forearm: { r: r.forearm, l: l.forearm },
    neck,
    shoulder: { r: r.shoulder, l: l.shoulder },
    elbow: { r: r.elbow, l: l.elbow },
    wrist: { r: r.wrist, l: l.wrist },
    lengthScale: s,
  };
}
