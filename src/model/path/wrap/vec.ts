// Three-vectors in Float64Arrays of length 3 for the wrapping code, which runs every step and allocates
// nothing: every function writes into an `out` that may alias its inputs.
export type V3 = Float64Array;

export function v3(): V3 {
  return new Float64Array(3);
}

export function set(out: V3, x: number, y: number, z: number): V3 {
  out[0] = x;
  out[1] = y;
  out[2] = z;
  return out;
}

export function copy(out: V3, a: ArrayLike<number>, o = 0): V3 {
  out[0] = a[o]!;
  out[1] = a[o + 1]!;
  out[2] = a[o + 2]!;
  return out;
}

export function sub(out: V3, a: V3, b: V3): V3 {
  out[0] = a[0]! - b[0]!;
  out[1] = a[1]! - b[1]!;
  out[2] = a[2]! - b[2]!;
  return out;
}

export function add(out: V3, a: V3, b: V3): V3 {
  out[0] = a[0]! + b[0]!;
  out[1] = a[1]! + b[1]!;
  out[2] = a[2]! + b[2]!;
  return out;
}

export function scale(out: V3, a: V3, s: number): V3 {
  out[0] = a[0]! * s;
  out[1] = a[1]! * s;
  out[2] = a[2]! * s;
  return out;
}

export function dot(a: V3, b: V3): number {
  return a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
}

export function cross(out: V3, a: V3, b: V3): V3 {
  const x = a[1]! * b[2]! - a[2]! * b[1]!;
  const y = a[2]! * b[0]! - a[0]! * b[2]!;
  const z = a[0]! * b[1]! - a[1]! * b[0]!;
  out[0] = x;
  out[1] = y;
  out[2] = z;
  return out;
}

function normSqr(a: V3): number {
  return a[0]! * a[0]! + a[1]! * a[1]! + a[2]! * a[2]!;
}

/** SimTK's Vec3::norm is sqrt of the sum of squares (not hypot): the same doubles as OpenSim. */
export function norm(a: V3): number {
  return Math.sqrt(normSqr(a));
}

export function distSqr(a: V3, b: V3): number {
  const x = a[0]! - b[0]!;
  const y = a[1]! - b[1]!;
  const z = a[2]! - b[2]!;
  return x * x + y * y + z * z;
}

/** distSqr(a, b) < distSqr(c, d), as a boolean (no double returned to box where the caller is not inlined into). */
export function nearer(a: V3, b: V3, c: V3, d: V3): boolean {
  return distSqr(a, b) < distSqr(c, d);
}

/** distSqr(a, b) < limit, as a boolean. */
export function within(a: V3, b: V3, limit: number): boolean {
  return distSqr(a, b) < limit;
}
