// exp: x = k ln2 + r with |r| <= ln2/2, a degree-5 remez fit of r (e^r + 1)/(e^r - 1), then 2^k (< 1 ulp).
// Ported from fdlibm 5.3 e_exp.c (http://www.netlib.org/fdlibm; FreeBSD msun e_exp.c is the same code),
// with V8 src/base/ieee754.cc's one change: exp(1) returns the correctly rounded e, as Node 20 does.
//
// ====================================================
// Copyright (C) 2004 by Sun Microsystems, Inc. All rights reserved.
//
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

import { fromWords } from './bits.ts';

const O_THRESHOLD = 709.782712893384; // above: overflow, 0x40862E42 FEFA39EF
const U_THRESHOLD = -745.1332191019411; // below: underflow to 0, 0xC0874910 D52D3051
const LN2_HI = 0.6931471803691238; // ln2 with 32 trailing zero bits, 0x3FE62E42 FEE00000
const LN2_LO = 1.9082149292705877e-10; // ln2 - LN2_HI, 0x3DEA39EF 35793C76
const INVLN2 = Math.LOG2E; // 1/ln2, 0x3FF71547 652B82FE
const P1 = 0.16666666666666602; // 0x3FC55555 5555553E
const P2 = -0.0027777777777015593; // 0xBF66C16C 16BEBD93
const P3 = 0.00006613756321437934; // 0x3F11566A AF25DE2C
const P4 = -0.0000016533902205465252; // 0xBEBBBD41 C5D26BF1
const P5 = 4.1381367970572385e-8; // 0x3E663769 72BEA4D0
const E = Math.E; // e rounded, 0x4005BF0A 8B145769 (V8's exp(1) special case)
const TWOM1000 = fromWords(0x01700000, 0); // 2^-1000
const TWO1023 = fromWords(0x7fe00000, 0); // 2^1023

// fdlibm branches on hx, the high word of |x|, against constants C. For |x| not NaN, hx >= C exactly when
// |x| >= the double with high word C and low word 0, so the same tests run as double comparisons: word
// access through typed arrays costs several ns a call in Chromium (sandboxed backing stores).
const AX_709 = fromWords(0x40862e42, 0); // hx >= 0x40862E42: |x| >= 709.78...
const AX_HALF_LN2 = fromWords(0x3fd62e43, 0); // hx > 0x3FD62E42: |x| > ln2/2
const AX_1P5_LN2 = fromWords(0x3ff0a2b2, 0); // hx < 0x3FF0A2B2: |x| < 1.5 ln2
const AX_2M28 = fromWords(0x3e300000, 0); // hx < 0x3E300000: |x| < 2^-28

// 2^e for e in [-1021, 1023]: 2^k, and 2^(k + 1000) for the subnormal results (fdlibm builds them with
// INSERT_WORDS).
const POW2_MIN = -1021;
const POW2: number[] = [];
for (let e = POW2_MIN; e <= 1023; e++) POW2.push(fromWords((0x3ff + e) << 20, 0));

/** Deterministic e^x: bit-identical on every engine (fdlibm; < 1 ulp). exp(+-0) = 1, exp(-Inf) = +0. */
export function exp(x: number): number {
  const ax = Math.abs(x);
  if (!(ax < AX_709)) {
    // |x| >= 709.78..., Inf or NaN
    if (Number.isNaN(x)) return x + x;
    if (ax === Number.POSITIVE_INFINITY) return x > 0 ? Number.POSITIVE_INFINITY : 0; // exp(+-Inf) = {Inf, 0}
    if (x > O_THRESHOLD) return Number.POSITIVE_INFINITY; // overflow
    if (x < U_THRESHOLD) return 0; // underflow
  }

  // Argument reduction: x = k ln2 + (hi - lo).
  let hi = 0;
  let lo = 0;
  let k = 0;
  let r = x;
  if (ax >= AX_HALF_LN2) {
    const neg = x < 0; // fdlibm's sign bit xsb (x is not -0 here)
    if (ax < AX_1P5_LN2) {
      // k = +-1
      if (x === 1) return E;
      hi = neg ? x + LN2_HI : x - LN2_HI;
      lo = neg ? -LN2_LO : LN2_LO;
      k = neg ? -1 : 1;
    } else {
      k = (INVLN2 * x + (neg ? -0.5 : 0.5)) | 0; // C (int) cast truncates
      hi = x - k * LN2_HI; // exact: k has at most 11 bits
      lo = k * LN2_LO;
    }
    r = hi - lo;
  } else if (ax < AX_2M28) {
    return 1 + x;
  }

  const t = r * r;
  const c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  if (k === 0) return 1 - ((r * c) / (c - 2) - r);
  const y = 1 - (lo - (r * c) / (2 - c) - hi);
  if (k >= -1021) {
    if (k === 1024) return y * 2 * TWO1023;
    return y * POW2[k - POW2_MIN]!; // y * 2^k
  }
  return y * POW2[k + 1000 - POW2_MIN]! * TWOM1000; // subnormal result: k >= -1075 here
}
