// Joint limits as OpenSim's CoordinateLimitForce models them, and the passive joints' springs: past a bound,
// a stiff torque pushing back and a damping torque, both ramped in over a transition zone (OpenSim 4.6
// CoordinateLimitForce.cpp uses a smooth step from 0 at the bound to 1 at bound + transition). Differences:
// the damping only opposes motion further past the bound (a joint leaving its limit is not held back), and the
// torques are solved implicitly (backward Euler) for all of a joint's axes at once, with the joint's mobility
// (jointState.ts), so a stiff limit cannot blow up at the physics step. Used for the ball joints, which
// Rapier's JS API cannot limit (the hinges use Rapier's own revolute limits), and for the passive springs.

export interface LimitParams {
  /** N m / rad past the bound (after the transition). */
  readonly stiffness: number;
  /** Damping as a fraction of critical for the coordinate's inertia: c = 2 zeta sqrt(k I). */
  readonly dampingRatio: number;
  /** rad over which stiffness and damping ramp in. */
  readonly transition: number;
}

/** N m s / rad: the limit's damping for a coordinate of inertia I. */
export function limitDamping(p: LimitParams, inertia: number): number {
  return 2 * p.dampingRatio * Math.sqrt(p.stiffness * inertia);
}

/** Cubic smooth step: 0 at x <= 0, 1 at x >= 1, zero slope at both ends. */
export function smoothStep(x: number): number {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * (3 - 2 * x);
}

/**
 * How far q lies past [lo, hi] (rad): positive above hi, negative below lo, 0 inside. An angle read in
 * (-pi, pi] wraps, so past a bound near +-pi it reappears at the other end: the nearer bound around the
 * circle wins.
 */
export function overshoot(q: number, lo: number, hi: number): number {
  if (q <= hi && q >= lo) return 0;
  const pastHi = positiveAngle(q - hi);
  const pastLo = positiveAngle(lo - q);
  return pastHi <= pastLo ? pastHi : -pastLo;
}

function positiveAngle(a: number): number {
  const t = a % (2 * Math.PI);
  return t < 0 ? t + 2 * Math.PI : t;
}

/**
 * 1 away from a ball joint's gimbal lock, fading to 0 as |cos q2| drops from 0.15 to 0.05 (q2 from 81 to 87
 * deg): there the first and third coordinates lose their meaning, and torques on them would kick the body.
 * The ragdoll's ranges keep q2 within 78 deg (spec.ts), so this only acts on a joint pushed well past its limit.
 */
export function gimbalWeight(cosQ2: number): number {
  return smoothStep((Math.abs(cosQ2) - 0.05) / 0.1);
}

/**
 * Backward-Euler torques of n (1 or 3) springs and dampers about a joint's axes: tau = -(f' + C v'), with the
 * spring force f' = f + h K v' and the rates v' = v + h G tau after the step, i.e.
 * (E + h D G) tau = -(f + D v) with D = diag(C + h K). f is the springs' force now (K times the stretch), G the
 * n x n mobility at g[o..] (row-major, stride 3). Writes tau into out[0..n-1].
 */
export function implicitTorques(
  n: number,
  k: Float64Array,
  c: Float64Array,
  f: Float64Array,
  v: Float64Array,
  vo: number,
  g: Float64Array,
  go: number,
  h: number,
  out: Float64Array,
): void {
  if (n === 1) {
    const d = c[0]! + h * k[0]!;
    out[0] = -(f[0]! + d * v[vo]!) / (1 + h * d * g[go]!);
    return;
  }
  // a = E + h D G, b = -(f + D v); Cramer's rule on the 3x3.
  for (let r = 0; r < 3; r++) {
    const d = c[r]! + h * k[r]!;
    for (let s = 0; s < 3; s++) a[3 * r + s] = (r === s ? 1 : 0) + h * d * g[go + 3 * r + s]!;
    b[r] = -(f[r]! + d * v[vo + r]!);
  }
  const det =
    a[0]! * (a[4]! * a[8]! - a[5]! * a[7]!) -
    a[1]! * (a[3]! * a[8]! - a[5]! * a[6]!) +
    a[2]! * (a[3]! * a[7]! - a[4]! * a[6]!);
  for (let col = 0; col < 3; col++) {
    // Replace column `col` by b.
    const m = (r: number, s: number) => (s === col ? b[r]! : a[3 * r + s]!);
    out[col] =
      (m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
        m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
        m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))) /
      det;
  }
}

const a = new Float64Array(9);
const b = new Float64Array(3);
