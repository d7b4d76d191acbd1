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
  const d0 = h * (c[0]! + h * k[0]!);
  const d1 = h * (c[1]! + h * k[1]!);
  const d2 = h * (c[2]! + h * k[2]!);
  const a00 = 1 + d0 * g[go]!;
  const a01 = d0 * g[go + 1]!;
  const a02 = d0 * g[go + 2]!;
  const a10 = d1 * g[go + 3]!;
  const a11 = 1 + d1 * g[go + 4]!;
  const a12 = d1 * g[go + 5]!;
  const a20 = d2 * g[go + 6]!;
  const a21 = d2 * g[go + 7]!;
  const a22 = 1 + d2 * g[go + 8]!;
  const b0 = -(f[0]! + (d0 / h) * v[vo]!);
  const b1 = -(f[1]! + (d1 / h) * v[vo + 1]!);
  const b2 = -(f[2]! + (d2 / h) * v[vo + 2]!);
  const c00 = a11 * a22 - a12 * a21;
  const c01 = a12 * a20 - a10 * a22;
  const c02 = a10 * a21 - a11 * a20;
  const det = a00 * c00 + a01 * c01 + a02 * c02;
  out[0] = (b0 * c00 + a01 * (a12 * b2 - b1 * a22) + a02 * (b1 * a21 - a11 * b2)) / det;
  out[1] = (a00 * (b1 * a22 - a12 * b2) + b0 * c01 + a02 * (a10 * b2 - b1 * a20)) / det;
  out[2] = (a00 * (a11 * b2 - b1 * a21) + a01 * (b1 * a20 - a10 * b2) + b0 * c02) / det;
}
