// The standing poses: side by side (standingPose), one foot ahead of the other (splitStance) and the lunge taken
// from it (lungePose), each checked on the body's own forward kinematics: soles flat and level, the COM over the
// point between them.
import { describe, expect, it } from 'vitest';
import { soleOf } from '../../../src/model/ragdoll/colliders.ts';
import { buildRagdollSpec, posesAt, type RagdollSpec } from '../../../src/model/ragdoll/spec.ts';
import {
  lungePose,
  MAX_STRIDE,
  STANDING_COM_ALONG_FOOT,
  splitStance,
  standingPose,
} from '../../../src/model/ragdoll/standing.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const specs = { hinge: buildRagdollSpec(model), subtalar: buildRagdollSpec(model, { subtalar: true }) };

/** Per foot (right, left): heel and toe (x, y) in ground. */
function soles(spec: RagdollSpec, q: Record<string, number>) {
  const poses = posesAt(model, spec, q);
  return (['r', 'l'] as const).map((side) => {
    const s = soleOf(spec, side);
    const t = poses[s.body]!;
    const r = t.rotation;
    const at = (x: number) => ({
      x: t.translation.x + r[0] * x + r[1] * s.y + r[2] * s.z,
      y: t.translation.y + r[3] * x + r[4] * s.y + r[5] * s.z,
    });
    return { heel: at(s.heel), toe: at(s.toe) };
  });
}

function comX(spec: RagdollSpec, q: Record<string, number>): number {
  const poses = posesAt(model, spec, q);
  let m = 0;
  let x = 0;
  spec.bodies.forEach((b, i) => {
    const t = poses[i]!;
    const c = b.mass.com;
    m += b.mass.mass;
    x += b.mass.mass * (t.translation.x + t.rotation[0] * c.x + t.rotation[1] * c.y + t.rotation[2] * c.z);
  });
  return x / m;
}

const over = (s: ReturnType<typeof soles>) =>
  0.5 * s.reduce((x, f) => x + f.heel.x + STANDING_COM_ALONG_FOOT * (f.toe.x - f.heel.x), 0);

describe.each(Object.entries(specs))('standing poses on %s feet', (_, spec) => {
  it('a split stance stands its stride apart, soles flat and level, the COM between them', () => {
    const upright = standingPose(model, spec);
    expect(splitStance(model, spec, 0)).toEqual(upright);
    for (const stride of [0.05, 0.3, -0.3, MAX_STRIDE, -MAX_STRIDE]) {
      const q = splitStance(model, spec, stride);
      const [r, l] = soles(spec, q);
      // The solver stops below 1e-11 in every residual.
      expect(r!.heel.x - l!.heel.x - stride).toBeCloseTo(0, 11);
      expect(r!.heel.y - l!.heel.y).toBeCloseTo(0, 11);
      for (const f of [r!, l!]) expect(f.toe.y - f.heel.y).toBeCloseTo(0, 11);
      expect(comX(spec, q) - over([r!, l!])).toBeCloseTo(0, 11);
      // The trunk as in standing; the front leg's knee bent, the back one's straight.
      expect(q.pelvis_tilt).toBe(upright.pelvis_tilt);
      const front = stride > 0 ? 'r' : 'l';
      expect(q[`knee_angle_${front}`]!).toBeLessThan(0);
      expect(q[`knee_angle_${front === 'r' ? 'l' : 'r'}`]).toBeUndefined();
    }
  });

  it('refuses a stride beyond MAX_STRIDE, naming it', () => {
    for (const stride of [0.51, -0.6, Number.NaN]) {
      expect(() => splitStance(model, spec, stride)).toThrow(
        `stride ${stride} m: a split stance is built for strides within 0.5 m`,
      );
    }
  });

  it('a lunge bends the front knee with the soles where the split stance put them, the COM over the same point', () => {
    const start = splitStance(model, spec, 0.3);
    const placed = soles(spec, start);
    const q = lungePose(model, spec, start, -0.55);
    const now = soles(spec, q);
    now.forEach((f, i) => {
      expect(f.heel.x - placed[i]!.heel.x).toBeCloseTo(0, 11);
      expect(f.heel.y - placed[i]!.heel.y).toBeCloseTo(0, 11);
      // The toe lies on the same flat line; gait2392's oblique ankle axis turns the foot about the vertical a
      // little as the ankle bends, which the heel-to-toe length along x shows (measured: 2.1e-5 m in front, 2.5e-4 m behind).
      expect(f.toe.y - placed[i]!.toe.y).toBeCloseTo(0, 11);
      expect(Math.abs(f.toe.x - placed[i]!.toe.x)).toBeLessThan(3e-4);
    });
    expect(comX(spec, q) - over(placed)).toBeCloseTo(0, 11);
    expect(q.knee_angle_r).toBe(-0.55);
    expect(q.pelvis_tilt).toBe(start.pelvis_tilt);
    // Lower than the stance, the back knee bent too, the back ankle short of gait2392's 30 deg (0.5236 rad).
    expect(q.pelvis_ty!).toBeLessThan(model.coordinates.find((c) => c.name === 'pelvis_ty')!.defaultValue);
    expect(q.knee_angle_l!).toBeLessThan(-0.3);
    expect(q.ankle_angle_l!).toBeLessThan(0.42);
  });
});
