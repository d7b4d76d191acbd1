// Bit access to IEEE-754 doubles for the fdlibm ports: one shared 8-byte scratch seen as a Float64Array
// and as two 32-bit words. Word order is the platform's; every platform we run (x64, arm64, their
// browsers) is little-endian, so word 0 is the low word and word 1 the high word. Checked at load so a
// big-endian engine fails loudly instead of computing garbage.

const f64 = new Float64Array(1);
const u32 = new Uint32Array(f64.buffer);

f64[0] = 1;
if (u32[1] !== 0x3ff00000 || u32[0] !== 0) {
  throw new Error('libm: this engine stores doubles big-endian; the word accessors assume little-endian');
}

/** High 32 bits (sign, exponent, top 20 mantissa bits) as a signed int32, like fdlibm's int32_t hx. */
export function highWord(x: number): number {
  f64[0] = x;
  return u32[1]! | 0;
}

/** Low 32 mantissa bits as an unsigned integer, like fdlibm's u_int32_t lx. */
export function lowWord(x: number): number {
  f64[0] = x;
  return u32[0]!;
}

/** The double whose high and low words are hi and lo (fdlibm INSERT_WORDS); any int32 or uint32 works. */
export function fromWords(hi: number, lo: number): number {
  u32[1] = hi;
  u32[0] = lo;
  return f64[0]!;
}

/** x with its low word replaced (fdlibm SET_LOW_WORD); lo = 0 keeps the top 21 significant bits. */
export function withLowWord(x: number, lo: number): number {
  f64[0] = x;
  u32[0] = lo;
  return f64[0]!;
}

/** x with its high word replaced (fdlibm SET_HIGH_WORD). */
export function withHighWord(x: number, hi: number): number {
  f64[0] = x;
  u32[1] = hi;
  return f64[0]!;
}

const TWO1023 = fromWords(0x7fe00000, 0); // 2^1023
const TWOM1022_TIMES_TWO53 = fromWords(0x03600000, 0); // 2^-1022 * 2^53 = 2^-969

/**
 * x * 2^n, correctly rounded (musl's scalbn): the scale is built from bits and applied by at most three
 * exact-or-once-rounded multiplications; the 2^53 step keeps subnormal results from rounding twice.
 */
export function scalbn(x: number, n: number): number {
  let y = x;
  let e = n;
  if (e > 1023) {
    y *= TWO1023;
    e -= 1023;
    if (e > 1023) {
      y *= TWO1023;
      e -= 1023;
      if (e > 1023) e = 1023;
    }
  } else if (e < -1022) {
    y *= TWOM1022_TIMES_TWO53;
    e += 1022 - 53;
    if (e < -1022) {
      y *= TWOM1022_TIMES_TWO53;
      e += 1022 - 53;
      if (e < -1022) e = -1022;
    }
  }
  return y * fromWords((0x3ff + e) << 20, 0);
}
