// Natural logarithm: x = 2^k (1 + f) with sqrt(2)/2 < 1 + f < sqrt(2), then log(1 + f) from
// s = f/(2 + f) and a degree-14 remez polynomial (< 1 ulp).
// Ported from FreeBSD msun e_log.c (fdlibm 5.3 lineage), the version V8 carries in src/base/ieee754.cc
// (what Node 20 runs for Math.log).
//
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

import { highWord, lowWord, withHighWord } from './bits.ts';

const LN2_HI = 0.6931471803691238; // 0x3FE62E42 FEE00000: k * LN2_HI exact for |k| < 2000
const LN2_LO = 1.9082149292705877e-10; // ln2 - LN2_HI, 0x3DEA39EF 35793C76
const TWO54 = 1.8014398509481984e16; // 2^54, scales subnormals up, 0x43500000 00000000
const LG1 = 0.6666666666666735; // 0x3FE55555 55555593
const LG2 = 0.3999999999940942; // 0x3FD99999 9997FA04
const LG3 = 0.2857142874366239; // 0x3FD24924 94229359
const LG4 = 0.22222198432149784; // 0x3FCC71C5 1D8E78AF
const LG5 = 0.1818357216161805; // 0x3FC74664 96CB03DE
const LG6 = 0.15313837699209373; // 0x3FC39A09 D078C69F
const LG7 = 0.14798198605116586; // 0x3FC2F112 DF3E5244

/** Deterministic ln x: bit-identical on every engine (fdlibm; < 1 ulp). log(+-0) = -Inf, log(x < 0) = NaN. */
export function log(x: number): number {
  let hx = highWord(x);
  let k = 0;
  let v = x;
  if (hx < 0x00100000) {
    // x < 2^-1022: zero, negative or subnormal
    if (((hx & 0x7fffffff) | lowWord(x)) === 0) return Number.NEGATIVE_INFINITY;
    if (hx < 0) return Number.NaN;
    k -= 54;
    v *= TWO54;
    hx = highWord(v);
  }
  if (hx >= 0x7ff00000) return v + v; // +Inf or NaN
  k += (hx >> 20) - 1023;
  hx &= 0x000fffff;
  const i = (hx + 0x95f64) & 0x100000;
  v = withHighWord(v, hx | (i ^ 0x3ff00000)); // normalise to x or x/2 in [sqrt(2)/2, sqrt(2))
  k += i >> 20;
  const f = v - 1;
  if ((0x000fffff & (2 + hx)) < 3) {
    // -2^-20 <= f < 2^-20
    if (f === 0) {
      if (k === 0) return 0;
      return k * LN2_HI + k * LN2_LO;
    }
    const r = f * f * (0.5 - 0.3333333333333333 * f);
    if (k === 0) return f - r;
    return k * LN2_HI - (r - k * LN2_LO - f);
  }
  const s = f / (2 + f);
  const dk = k;
  const z = s * s;
  let ii = hx - 0x6147a;
  const w = z * z;
  const j = 0x6b851 - hx;
  const t1 = w * (LG2 + w * (LG4 + w * LG6));
  const t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)));
  ii |= j;
  const r = t2 + t1;
  if (ii > 0) {
    const hfsq = 0.5 * f * f;
    if (k === 0) return f - (hfsq - s * (hfsq + r));
    return dk * LN2_HI - (hfsq - (s * (hfsq + r) + dk * LN2_LO) - f);
  }
  if (k === 0) return f - s * (f - r);
  return dk * LN2_HI - (s * (f - r) - dk * LN2_LO - f);
}
