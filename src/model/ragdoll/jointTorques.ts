// The joint torques the ragdoll adds itself: the ball joints' limits (Rapier's JS API cannot limit them; the
// hinges use Rapier's own revolute limits) and the passive joints' springs and dampers (neck, shoulders,
// elbows: no muscle crosses them). Solved implicitly per joint (limits.ts) with the joint's current mobility.
import type { JointState } from './jointState.ts';
import { gimbalWeight, implicitTorques, limitDamping, overshoot, smoothStep } from './limits.ts';
import type { RagdollSpec } from './spec.ts';

export class JointTorques {
  private readonly k = new Float64Array(3);
  private readonly c = new Float64Array(3);
  private readonly f = new Float64Array(3);
  private readonly past = new Float64Array(3);
  private readonly tau = new Float64Array(3);

  constructor(
    private readonly spec: RagdollSpec,
    private readonly dt: number,
    /** The lumbar joint is a fixed joint: nothing to limit. */
    private readonly lumbarLocked: boolean,
  ) {}

  /** Adds every acting limit and spring to `wrenches` as couples, for the state of joints' last update(). */
  add(joints: JointState, poses: Float64Array, wrenches: Float64Array): void {
    const q = joints.q;
    const v = joints.qdot;
    const g = joints.mobility;
    const specs = this.spec.joints;
    const { k, c, f, past, tau } = this;
    for (let j = 0; j < specs.length; j++) {
      const s = specs[j]!;
      if (this.lumbarLocked && s.name === 'back') continue;
      if (!s.limit && !s.passive) continue;
      const o = joints.offset(j);
      const n = s.kind === 'ball' ? 3 : 1;
      let active = false;
      let mobile = false;
      for (let a = 0; a < n; a++) {
        const qa = q[o + a]!;
        const va = v[o + a]!;
        let ka = 0;
        let ca = 0;
        let fa = 0;
        past[a] = 0;
        const l = s.limit;
        if (l) {
          const r = s.ranges[a]!;
          const x = overshoot(qa, r[0], r[1]);
          past[a] = x;
          if (x !== 0) {
            const ramp = smoothStep(Math.abs(x) / l.transition);
            ka += ramp * l.stiffness;
            // Damping against motion further out only, critical for the axis's own inertia 1 / G_aa.
            if (x * va > 0) {
              if (!mobile) joints.updateMobility(j);
              mobile = true;
              ca += ramp * limitDamping(l, 1 / g[9 * j + 4 * a]!);
            }
            fa += ramp * l.stiffness * x;
          }
        }
        const p = s.passive;
        if (p) {
          ka += p.stiffness;
          ca += p.damping;
          fa += p.stiffness * qa;
        }
        k[a] = ka;
        c[a] = ca;
        f[a] = fa;
        if (ka !== 0 || ca !== 0) active = true;
      }
      if (!active) continue;
      if (!mobile) joints.updateMobility(j);
      implicitTorques(n, k, c, f, v, o, g, 9 * j, this.dt, tau);
      // A limit alone never pulls a joint further out (its damper may not hold a joint leaving the limit).
      if (!s.passive) {
        for (let a = 0; a < n; a++) {
          if (past[a]! > 0) tau[a] = Math.min(tau[a]!, 0);
          else if (past[a]! < 0) tau[a] = Math.max(tau[a]!, 0);
        }
      }
      if (n === 3) {
        // Near gimbal lock the first and third coordinates are ill-defined: no torque on them there.
        const w = gimbalWeight(joints.cosSecond(j));
        joints.addJointTorque(j, w * tau[0]!, tau[1]!, w * tau[2]!, poses, wrenches);
      } else {
        joints.addJointTorque(j, tau[0]!, 0, 0, poses, wrenches);
      }
    }
  }
}
