// The muscles' shared geometry on the ragdoll: moment arms against finite differences of its own MTU lengths,
// the tensions' wrenches adding up to no net force or torque, and the lean pass's lengths equal to the full one's.
import { describe, expect, it } from 'vitest';
import { kinematicTree } from '../../../src/model/kinematics/tree.ts';
import { apply } from '../../../src/model/math/mat3.ts';
import { fromMat3 } from '../../../src/model/math/quat.ts';
import { transformPoint } from '../../../src/model/math/transform.ts';
import { MuscleGeometry } from '../../../src/model/ragdoll/muscleGeometry.ts';
import { buildRagdollSpec, posesAt } from '../../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const spec = buildRagdollSpec(model);
const tree = kinematicTree(model);
const POSE = {
  hip_flexion_r: 0.4,
  hip_adduction_r: -0.1,
  knee_angle_r: -0.7,
  ankle_angle_r: 0.15,
  hip_flexion_l: -0.2,
};

/** Ragdoll body poses (POSE_STRIDE) and model coordinates (kinematicTree order) at coordinate values q. */
function state(q: Record<string, number>): { poses: Float64Array; modelQ: Float64Array } {
  const poses = new Float64Array(7 * spec.bodies.length);
  posesAt(model, spec, q).forEach((t, b) => {
    const r = fromMat3(t.rotation);
    poses.set([t.translation.x, t.translation.y, t.translation.z, r.x, r.y, r.z, r.w], 7 * b);
  });
  const modelQ = Float64Array.from(
    tree.coordinates,
    (c) => q[c] ?? model.coordinates.find((m) => m.name === c)!.defaultValue,
  );
  return { poses, modelQ };
}

describe('MuscleGeometry', () => {
  it('gives moment arms equal to -dL/dq of its own lengths (a pin joint and a ball joint first axis)', () => {
    const geometry = new MuscleGeometry(model, spec);
    // Both are the first (or only) axis of their joint, so the axis is fixed in the parent body (spec.ts).
    const names = ['ankle_angle_r', 'hip_flexion_r'];
    const joints = names.map((n) => spec.joints.findIndex((j) => j.coordinates.includes(n)));
    const axes = geometry.axes(names, joints);
    const at = state(POSE);
    const ragdollPoses = posesAt(model, spec, POSE);
    joints.forEach((j, k) => {
      const joint = spec.joints[j]!;
      const parent = ragdollPoses[joint.parent]!;
      const u = apply(parent.rotation, joint.axes[0]!);
      const c = transformPoint(parent, joint.parentFrame.translation);
      axes.axis.set([u.x, u.y, u.z], 3 * k);
      axes.centre.set([c.x, c.y, c.z], 3 * k);
    });
    geometry.update(at.poses, at.modelQ);
    const arms = new Float64Array(model.muscles.length * names.length);
    geometry.momentArms(axes, arms);
    const h = 1e-6;
    let crossing = 0;
    names.forEach((name, k) => {
      const lengthAt = (dq: number) => {
        const s = state({ ...POSE, [name]: POSE[name as keyof typeof POSE] + dq });
        geometry.update(s.poses, s.modelQ);
        return Float64Array.from(geometry.lengths);
      };
      const plus = lengthAt(h);
      const minus = lengthAt(-h);
      model.muscles.forEach((_, i) => {
        const fd = -(plus[i]! - minus[i]!) / (2 * h);
        if (Math.abs(fd) > 1e-4) crossing++;
        expect(Math.abs(arms[i * names.length + k]! - fd)).toBeLessThan(1e-9);
      });
    });
    expect(crossing).toBeGreaterThan(20);
    // Measured: within 1e-9 m of the central differences (h = 1e-6 rad).
  });

  it("puts tensions on the ragdoll's bodies with no net force or torque; the lean pass's lengths are the full one's", () => {
    const geometry = new MuscleGeometry(model, spec);
    const at = state(POSE);
    geometry.updateLengths(at.poses, at.modelQ);
    const lean = Float64Array.from(geometry.lengths);
    const tensions = Float64Array.from(model.muscles, (_, i) => 100 + 37 * i);
    const wrenches = new Float64Array(6 * spec.bodies.length);
    const generalized = new Float64Array(tree.coordinates.length);
    geometry.applyTensions(tensions, at.poses, wrenches, generalized);
    const total = [0, 0, 0, 0, 0, 0];
    let scale = 0;
    for (let b = 0; b < spec.bodies.length; b++) {
      const [fx, fy, fz, tx, ty, tz] = Array.from(wrenches.subarray(6 * b, 6 * b + 6)) as number[];
      const [ox, oy, oz] = Array.from(at.poses.subarray(7 * b, 7 * b + 3)) as number[];
      total[0]! += fx!;
      total[1]! += fy!;
      total[2]! += fz!;
      total[3]! += tx! + (oy! * fz! - oz! * fy!);
      total[4]! += ty! + (oz! * fx! - ox! * fz!);
      total[5]! += tz! + (ox! * fy! - oy! * fx!);
      scale = Math.max(scale, Math.hypot(fx!, fy!, fz!));
    }
    expect(scale).toBeGreaterThan(100);
    for (const t of total) expect(Math.abs(t)).toBeLessThan(1e-10 * scale);
    // The knee's moving points exert a generalized force on the knee coordinates only.
    const knee = tree.coordinates.indexOf('knee_angle_r');
    expect(Math.abs(generalized[knee]!)).toBeGreaterThan(0);
    geometry.update(at.poses, at.modelQ);
    lean.forEach((l, i) => {
      expect(Math.abs(geometry.lengths[i]! - l)).toBeLessThan(1e-15);
    });
  });
});
