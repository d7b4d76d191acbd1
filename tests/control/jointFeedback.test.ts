// The feedback law on an ideal joint: inertia I driven by the demanded torque minus gravity (and, when asked,
// a constant torque the law does not know about), integrated with the control interval.
import { describe, expect, it } from 'vitest';
import { DEFAULT_GAINS, type FeedbackGains, JointFeedback } from '../../src/control/jointFeedback.ts';

const DT = 0.004;

/** Runs one coordinate from rest at 0 toward `target`; returns q and the reference over time. */
function run(
  target: number,
  inertia: number,
  unknownTorque: number,
  seconds: number,
  gains: FeedbackGains = DEFAULT_GAINS,
): { q: number[]; r: number[] } {
  const fb = new JointFeedback(1, gains);
  const hold = Float64Array.of(5); // gravity's pull is -5 N m, known to the law
  const torque = new Float64Array(1);
  const J = new Float64Array(1);
  let q = 0;
  let v = 0;
  fb.start([q]);
  const qs: number[] = [];
  const rs: number[] = [];
  for (let t = 0; t < seconds; t += DT) {
    fb.update(DT, [target], [q], [v], [inertia], hold, torque, J);
    const accel = (torque[0]! - hold[0]! - unknownTorque) / inertia;
    v += accel * DT;
    q += v * DT;
    qs.push(q);
    rs.push(fb.reference[0]!);
  }
  return { q: qs, r: rs };
}

describe('JointFeedback', () => {
  it('moves the reference to the target without overshoot (critically damped)', () => {
    const { r } = run(1, 0.5, 0, 2);
    for (let i = 1; i < r.length; i++) expect(r[i]!).toBeGreaterThanOrEqual(r[i - 1]! - 1e-12);
    expect(Math.max(...r)).toBeLessThanOrEqual(1);
    // (1 + w t) e^{-w t} < 1 % at w t = 6.64.
    const t99 = r.findIndex((x) => x > 0.99) * DT;
    expect(t99).toBeGreaterThan(6.0 / DEFAULT_GAINS.referenceFrequency);
    expect(t99).toBeLessThan(7.5 / DEFAULT_GAINS.referenceFrequency);
  });

  it('follows the reference closely on an ideal joint, for the foot and for the thigh', () => {
    for (const inertia of [0.015, 3]) {
      const { q, r } = run(1, inertia, 0, 2);
      const lag = Math.max(...q.map((x, i) => Math.abs(x - r[i]!)));
      expect(lag).toBeLessThan(0.02); // rad, on a 1 rad move at a 4 ms interval
      expect(Math.abs(q.at(-1)! - 1)).toBeLessThan(1e-3);
    }
  });

  it('takes out a constant torque it does not know about, which the proportional term alone cannot', () => {
    const inertia = 0.5;
    const unknown = 2; // N m
    const withIntegral = run(0.5, inertia, unknown, 4);
    expect(Math.abs(withIntegral.q.at(-1)! - 0.5)).toBeLessThan(1e-3);
    const without = run(0.5, inertia, unknown, 4, {
      ...DEFAULT_GAINS,
      integralTime: Number.POSITIVE_INFINITY,
    });
    const w2 = DEFAULT_GAINS.frequency ** 2;
    expect(without.q.at(-1)! - 0.5).toBeCloseTo(-unknown / (inertia * w2), 4);
  });

  it('clamps the integral (anti-windup) and only integrates near the reference', () => {
    const fb = new JointFeedback(1);
    const torque = new Float64Array(1);
    const J = new Float64Array(1);
    fb.start([0]);
    // Held 0.1 rad away (more than the 5 deg band): no integration.
    for (let i = 0; i < 100; i++) fb.update(DT, [0], [0.1], [0], [1], [0], torque, J);
    expect(fb.integral[0]).toBe(0);
    // Held 0.05 rad away for a long time: the integral stops at its limit.
    for (let i = 0; i < 5000; i++) fb.update(DT, [0], [-0.05], [0], [1], [0], torque, J);
    expect(fb.integral[0]).toBeCloseTo(DEFAULT_GAINS.integralLimit * DEFAULT_GAINS.integralTime, 12);
    expect(J[0]).toBe(1);
    fb.update(DT, [0], [0], [0], [0.01], [0], torque, J);
    expect(J[0]).toBe(DEFAULT_GAINS.minimumInertia);
  });
});
