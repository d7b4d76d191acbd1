// The standing pose: the body on flat feet, leaned about the ankles so that its centre of mass lies over the feet
// rather than behind the ankles (where gait2392's default pose puts it). The pelvis tilts forward by the lean and
// each ankle takes what keeps its sole flat (gait2392's pelvis tilt, hip flexion, knee and ankle angles turn about
// nearly parallel axes: the sole's pitch is their sum); nothing else moves.
import { atan2 } from '../math/libm.ts';
import type { Transform } from '../math/transform.ts';
import { solveSquare } from '../multibody/coordinates.ts';
import type { Model } from '../schema.ts';
import { soleOf } from './colliders.ts';
import { posesAt, type RagdollSpec } from './spec.ts';

/** m: a pose whose one foot stands more than this above the other lifts it (the stance's plan, the ghost). */
export const LIFT_HEIGHT = 0.02;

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
    let want = 0;
    for (const s of soles) {
      const t = poses[s.body]!;
      const local = s.heel + along * (s.toe - s.heel);
      want += 0.5 * (t.translation.x + t.rotation[0] * local + t.rotation[1] * s.y + t.rotation[2] * s.z);
    }
    return comX(spec, poses) - want;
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

/** m: the longest stride a split stance is built for (legs about 0.9 m long: thighs 16 deg off vertical). */
export const MAX_STRIDE = 0.5;

/** Where the soles stand at a pose: per foot (right, left) the heel's x and y in ground and the sole's pitch. */
interface SolePlace {
  heelX: number;
  heelY: number;
  toeX: number;
  pitch: number;
}

function solesAt(spec: RagdollSpec, poses: readonly Transform[]): SolePlace[] {
  return (['r', 'l'] as const).map((side) => {
    const s = soleOf(spec, side);
    const t = poses[s.body]!;
    const r = t.rotation;
    const heelX = t.translation.x + r[0] * s.heel + r[1] * s.y + r[2] * s.z;
    const heelY = t.translation.y + r[3] * s.heel + r[4] * s.y + r[5] * s.z;
    const toeX = t.translation.x + r[0] * s.toe + r[1] * s.y + r[2] * s.z;
    const toeY = t.translation.y + r[3] * s.toe + r[4] * s.y + r[5] * s.z;
    return { heelX, heelY, toeX, pitch: atan2(toeY - heelY, toeX - heelX) };
  });
}

/** x of the whole body's COM in ground at these body poses (spec order). */
function comX(spec: RagdollSpec, poses: readonly Transform[]): number {
  let m = 0;
  let x = 0;
  spec.bodies.forEach((b, i) => {
    const t = poses[i]!;
    const c = b.mass.com;
    const r = t.rotation;
    m += b.mass.mass;
    x += b.mass.mass * (t.translation.x + r[0] * c.x + r[1] * c.y + r[2] * c.z);
  });
  return x / m;
}

/** The point between the soles the COM stands over: `along` of each from heel to toe, halfway between them. */
function between(soles: readonly SolePlace[], along: number): number {
  return 0.5 * soles.reduce((x, s) => x + s.heelX + along * (s.toeX - s.heelX), 0);
}

/**
 * Newton's method on `unknowns` (coordinate names, rad) until every residual is below 1e-11 (m, rad), the Jacobian
 * by forward differences, steps limited to 0.1 rad; throws `failure` when it does not get there.
 */
function solvePose(
  start: Record<string, number>,
  unknowns: readonly string[],
  residuals: (q: Readonly<Record<string, number>>) => number[],
  failure: string,
): Record<string, number> {
  const q = { ...start };
  const n = unknowns.length;
  const h = 1e-7;
  for (let iteration = 0; iteration < 40; iteration++) {
    const r = residuals(q);
    if (r.every((v) => Math.abs(v) < 1e-11)) return q;
    const a = new Float64Array(n * n);
    unknowns.forEach((u, j) => {
      const moved = residuals({ ...q, [u]: q[u]! + h });
      for (let i = 0; i < n; i++) a[i * n + j] = (moved[i]! - r[i]!) / h;
    });
    const dx = solveSquare(
      a,
      Float64Array.from(r, (v) => -v),
      n,
    );
    let big = 0;
    for (const d of dx) big = Math.max(big, Math.abs(d));
    const f = big > 0.1 ? 0.1 / big : 1;
    unknowns.forEach((u, j) => {
      q[u] = q[u]! + f * dx[j]!;
    });
  }
  throw new Error(failure);
}

/**
 * Standing with the right foot `stride` m ahead of the left (heel to heel along x; negative: the left ahead), soles
 * flat and level, the pelvis tilted as in standingPose, the COM over `along` of the soles between them: the hips
 * and the ankles take the stride, the front knee bends what brings the pelvis over that point (legs of one length
 * would put it over the ankles' midpoint, behind it). stride 0 is standingPose.
 */
export function splitStance(
  model: Model,
  spec: RagdollSpec,
  stride: number,
  along = STANDING_COM_ALONG_FOOT,
): Record<string, number> {
  const standing = standingPose(model, spec, along);
  if (stride === 0) return standing;
  if (!(Math.abs(stride) <= MAX_STRIDE)) {
    throw new Error(`stride ${stride} m: a split stance is built for strides within ${MAX_STRIDE} m`);
  }
  const lean = -standing.pelvis_tilt!;
  const front = stride > 0 ? 'r' : 'l';
  // The legs' first guess: each thigh half the stride's angle off vertical (legs about 0.9 m long).
  const half = 0.5 * stride;
  const guess: Record<string, number> = {
    pelvis_tilt: -lean,
    hip_flexion_r: lean + half,
    hip_flexion_l: lean - half,
    [`knee_angle_${front}`]: -0.05,
  };
  guess.ankle_angle_r = lean - guess.hip_flexion_r! - (guess.knee_angle_r ?? 0);
  guess.ankle_angle_l = lean - guess.hip_flexion_l! - (guess.knee_angle_l ?? 0);
  return solvePose(
    guess,
    ['hip_flexion_r', 'hip_flexion_l', `knee_angle_${front}`, 'ankle_angle_r', 'ankle_angle_l'],
    (q) => {
      const poses = posesAt(model, spec, q);
      const [r, l] = solesAt(spec, poses);
      return [
        r!.heelY - l!.heelY,
        r!.pitch,
        l!.pitch,
        r!.heelX - l!.heelX - stride,
        comX(spec, poses) - between([r!, l!], along),
      ];
    },
    `stride ${stride} m: no split stance with flat soles found`,
  );
}

/**
 * A lunge from a split stance (`start`: splitStance's): the front knee bent to `frontKnee` (rad, OpenSim sign),
 * the soles where they stood and flat, the pelvis tilted as it was and the COM over the same point. Returns the
 * pose: the hips and the back knee are what the legs' closed loop asks, the ankles what keeps the soles flat.
 */
export function lungePose(
  model: Model,
  spec: RagdollSpec,
  start: Readonly<Record<string, number>>,
  frontKnee: number,
  along = STANDING_COM_ALONG_FOOT,
): Record<string, number> {
  const placed = solesAt(spec, posesAt(model, spec, start));
  const front = placed[0]!.heelX >= placed[1]!.heelX ? 'r' : 'l';
  const back = front === 'r' ? 'l' : 'r';
  const over = between(placed, along);
  const ty = model.coordinates.find((c) => c.name === 'pelvis_ty')?.defaultValue ?? 0;
  return solvePose(
    // The back knee a little bent to begin with: straight, the leg's length has no derivative.
    {
      pelvis_tx: 0,
      pelvis_ty: ty,
      ...start,
      [`knee_angle_${front}`]: frontKnee,
      [`knee_angle_${back}`]: -0.1,
    },
    [
      'pelvis_tx',
      'pelvis_ty',
      'hip_flexion_r',
      'hip_flexion_l',
      `knee_angle_${back}`,
      'ankle_angle_r',
      'ankle_angle_l',
    ],
    (q) => {
      const poses = posesAt(model, spec, q);
      return [
        ...solesAt(spec, poses).flatMap((s, f) => [
          s.heelX - placed[f]!.heelX,
          s.heelY - placed[f]!.heelY,
          s.pitch,
        ]),
        comX(spec, poses) - over,
      ];
    },
    `front knee ${frontKnee} rad: no lunge with the soles where they stand found`,
  );
}
