// The standing pose: the body on flat feet, leaned about the ankles so that its centre of mass lies over the feet
// rather than behind the ankles (where gait2392's default pose puts it). The pelvis tilts forward by the lean and
// each ankle takes what keeps its sole flat (gait2392's pelvis tilt, hip flexion, knee and ankle angles turn about
// nearly parallel axes: the sole's pitch is their sum); nothing else moves.
import type { Model } from '../schema.ts';
import { soleOf } from './colliders.ts';
import { posesAt, type RagdollSpec } from './spec.ts';

/** Quiet standing puts the COM a few centimetres ahead of the ankles (Winter 1995, Gait Posture 3:193). */
export const STANDING_COM_ALONG_FOOT = 0.4;

/**
 * The standing pose's coordinates (rad): pelvis_tilt = -lean and ankle_angle_s = lean - hip_flexion_s -
 * knee_angle_s (flat soles), with the lean that puts the COM over `along` of the soles from heel to toe (0 heel,
 * 1 toe), the others at `base` (a squat's hips and knees, say).
 */
export function standingPose(
  model: Model,
  spec: RagdollSpec,
  along = STANDING_COM_ALONG_FOOT,
  base: Readonly<Record<string, number>> = {},
): Record<string, number> {
  const soles = (['r', 'l'] as const).map((side) => soleOf(spec, side));
  const flat = (side: string, lean: number) =>
    lean - (base[`hip_flexion_${side}`] ?? 0) - (base[`knee_angle_${side}`] ?? 0);
  const pose = (lean: number) => ({
    ...base,
    pelvis_tilt: -lean,
    ankle_angle_r: flat('r', lean),
    ankle_angle_l: flat('l', lean),
  });
  // x of the COM less x of the wanted point over the feet, at a lean: the lean's root by the secant method.
  const offset = (lean: number): number => {
    const poses = posesAt(model, spec, pose(lean));
    let m = 0;
    let x = 0;
    spec.bodies.forEach((b, i) => {
      const t = poses[i]!;
      const c = b.mass.com;
      const r = t.rotation;
      m += b.mass.mass;
      x += b.mass.mass * (t.translation.x + r[0] * c.x + r[1] * c.y + r[2] * c.z);
    });
    let want = 0;
    for (const s of soles) {
      const t = poses[s.body]!;
      const local = s.heel + along * (s.toe - s.heel);
      want += 0.5 * (t.translation.x + t.rotation[0] * local + t.rotation[1] * s.y + t.rotation[2] * s.z);
    }
    return x / m - want;
  };
  let a = 0;
  let b = 0.05;
  let fa = offset(a);
  let fb = offset(b);
  for (let i = 0; i < 8 && Math.abs(fb) > 1e-9 && fb !== fa; i++) {
    const c = b - (fb * (b - a)) / (fb - fa);
    a = b;
    fa = fb;
    b = c;
    fb = offset(b);
  }
  return pose(b);
}
