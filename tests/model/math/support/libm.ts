// Test support for the libm tests: a seeded generator of doubles and ulp distances.

const f64 = new Float64Array(1);
const u32 = new Uint32Array(f64.buffer);
const u64 = new BigUint64Array(f64.buffer);

/** Bits of x as a 16-digit hex string, e.g. '3ff0000000000000'. */
export function bitsHex(x: number): string {
  f64[0] = x;
  return u64[0]!.toString(16).padStart(16, '0');
}

export function fromHex(hex: string): number {
  u64[0] = BigInt(`0x${hex}`);
  return f64[0]!;
}

/** Same value, telling +0 from -0 and treating every NaN as one. */
export function sameValue(a: number, b: number): boolean {
  return Object.is(a, b) || (Number.isNaN(a) && Number.isNaN(b));
}

// Position of x on the line of doubles: ..., -min subnormal, 0 (both zeros), min subnormal, ...
function ordinal(x: number): bigint {
  f64[0] = x;
  const b = u64[0]!;
  return b >> 63n ? -(b & 0x7fffffffffffffffn) : b;
}

/** Number of doubles between a and b (0 when equal, Infinity when one is NaN and the other not). */
export function ulpDistance(a: number, b: number): number {
  if (sameValue(a, b) || a === b) return 0;
  if (Number.isNaN(a) || Number.isNaN(b)) return Number.POSITIVE_INFINITY;
  const d = ordinal(a) - ordinal(b);
  return Number(d < 0n ? -d : d);
}

/** x moved by n doubles along the line of doubles (n may be negative). */
export function nudge(x: number, n: number): number {
  f64[0] = x;
  const o = ordinal(x) + BigInt(n);
  u64[0] = o < 0n ? -o | 0x8000000000000000n : o;
  return f64[0]!;
}

/** Seeded generator (mulberry32) of doubles for reproducible sweeps. */
export class Doubles {
  private state: number;

  constructor(seed: number) {
    this.state = seed >>> 0;
  }

  u32(): number {
    this.state = (this.state + 0x6d2b79f5) >>> 0;
    let t = this.state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return (t ^ (t >>> 14)) >>> 0;
  }

  /** Uniform in [0, 1) with 53 random bits. */
  unit(): number {
    return ((this.u32() >>> 5) * 67108864 + (this.u32() >>> 6)) / 9007199254740992;
  }

  uniform(lo: number, hi: number): number {
    return lo + (hi - lo) * this.unit();
  }

  /** Magnitude log-uniform in [10^lo, 10^hi], random sign unless positive. */
  logUniform(lo: number, hi: number, positive = false): number {
    const m = 10 ** this.uniform(lo, hi);
    return positive || this.u32() & 1 ? m : -m;
  }

  /** Any finite double, every bit pattern equally likely (so mostly huge or tiny magnitudes). */
  finiteBits(): number {
    for (;;) {
      u32[0] = this.u32();
      u32[1] = this.u32();
      const x = f64[0]!;
      if (Number.isFinite(x)) return x;
    }
  }
}

// x = m * 2^e exactly, for finite non-zero x (m a BigInt, sign dropped).
function decompose(x: number): { m: bigint; e: number } {
  f64[0] = x;
  const b = u64[0]! & 0x7fffffffffffffffn;
  const biased = Number(b >> 52n);
  const frac = b & 0xfffffffffffffn;
  return biased === 0 ? { m: frac, e: -1074 } : { m: frac | 0x10000000000000n, e: biased - 1075 };
}

function isqrt(n: bigint): bigint {
  if (n < 2n) return n;
  const guess = BigInt(Math.floor(Math.sqrt(Number(n)))) + 1n; // 53 good bits while n < 2^1000
  let x = (guess + n / guess) >> 1n; // one Newton step from any guess lands at or above the root
  for (;;) {
    const y = (x + n / x) >> 1n;
    if (y >= x) break;
    x = y;
  }
  while (x * x > n) x -= 1n;
  while ((x + 1n) * (x + 1n) <= n) x += 1n;
  return x;
}

const EXTRA_BITS = 32;

/**
 * Signed error of r against the exact sqrt(sum of xs^2), in units of ulp(r), resolved to 2^-32 ulp.
 * Exact integer arithmetic throughout (r must be a positive normal double).
 */
export function sqrtSumSquaresErrorUlps(r: number, xs: readonly number[]): number {
  const parts = xs.filter((x) => x !== 0).map(decompose);
  if (parts.length === 0) return r === 0 ? 0 : Number.POSITIVE_INFINITY;
  const emin = Math.min(...parts.map((p) => 2 * p.e));
  let sm = 0n;
  for (const p of parts) sm += (p.m * p.m) << BigInt(2 * p.e - emin);
  const rr = decompose(r);
  // sqrt(S) / 2^(er - P) = sqrt(sm * 2^(emin - 2 er + 2P))
  const sh = emin - 2 * rr.e + 2 * EXTRA_BITS;
  const n = sh >= 0 ? sm << BigInt(sh) : sm >> BigInt(-sh);
  const root = isqrt(n);
  return Number((rr.m << BigInt(EXTRA_BITS)) - root) / 2 ** EXTRA_BITS;
}
