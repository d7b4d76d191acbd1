// asin and acos from one rational fit R(z) of (asin(x) - x)/x^3 on [0, 0.5]; larger |x| go through
// asin(x) = pi/2 - 2 asin(sqrt((1 - x)/2)) with a hi/lo split of the square root.
// Ported from fdlibm 5.3 e_asin.c and e_acos.c (http://www.netlib.org/fdlibm; FreeBSD msun carries the same
// code), as in V8 src/base/ieee754.cc (what Node 20 runs for Math.asin/Math.acos).
//
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

import { highWord, lowWord, withLowWord } from './bits.ts';

const PI = Math.PI; // 0x400921FB 54442D18
const PIO2_HI = 1.5707963267948966; // 0x3FF921FB 54442D18
const PIO2_LO = 6.123233995736766e-17; // pi/2 - PIO2_HI, 0x3C91A626 33145C07
const PIO4_HI = 0.7853981633974483; // 0x3FE921FB 54442D18
// R(z) = P(z)/Q(z), |(asin(x) - x)/x^3 - R(x^2)| < 2^-58.75 (fdlibm e_asin.c).
const PS0 = 0.16666666666666666; // 0x3FC55555 55555555
const PS1 = -0.3255658186224009; // 0xBFD4D612 03EB6F7D
const PS2 = 0.20121253213486293; // 0x3FC9C155 0E884455
const PS3 = -0.04005553450067941; // 0xBFA48228 B5688F3B
const PS4 = 0.0007915349942898145; // 0x3F49EFE0 7501B288
const PS5 = 3.479331075960212e-5; // 0x3F023DE1 0DFDF709
const QS1 = -2.403394911734414; // 0xC0033A27 1C8A2D4B
const QS2 = 2.0209457602335057; // 0x40002AE5 9C598AC8
const QS3 = -0.6882839716054533; // 0xBFE6066C 1B8D0159
const QS4 = 0.07703815055590194; // 0x3FB3B8C5 B12E9282

function p(z: number): number {
  return z * (PS0 + z * (PS1 + z * (PS2 + z * (PS3 + z * (PS4 + z * PS5)))));
}

function q(z: number): number {
  return 1 + z * (QS1 + z * (QS2 + z * (QS3 + z * QS4)));
}

/** Deterministic arcsine in [-pi/2, pi/2]: bit-identical on every engine (fdlibm; < 1 ulp). |x| > 1 gives NaN. */
export function asin(x: number): number {
  const hx = highWord(x);
  const ix = hx & 0x7fffffff;
  if (ix >= 0x3ff00000) {
    // |x| >= 1
    if (((ix - 0x3ff00000) | lowWord(x)) === 0) return x * PIO2_HI + x * PIO2_LO; // asin(+-1) = +-pi/2
    return Number.NaN; // |x| > 1 or NaN
  }
  if (ix < 0x3fe00000) {
    // |x| < 0.5
    if (ix < 0x3e400000) return x; // |x| < 2^-27
    const t = x * x;
    return x + x * (p(t) / q(t));
  }
  // 0.5 <= |x| < 1
  const t = (1 - Math.abs(x)) * 0.5;
  const pt = p(t);
  const qt = q(t);
  const s = Math.sqrt(t); // correctly rounded (IEEE-754 sqrt)
  let r: number;
  if (ix >= 0x3fef3333) {
    // |x| > 0.975
    r = PIO2_HI - (2 * (s + s * (pt / qt)) - PIO2_LO);
  } else {
    const w = withLowWord(s, 0); // high 21 bits of s
    const c = (t - w * w) / (s + w); // w + c ~ sqrt(t)
    const pp = 2 * s * (pt / qt) - (PIO2_LO - 2 * c);
    const qq = PIO4_HI - 2 * w;
    r = PIO4_HI - (pp - qq);
  }
  return hx > 0 ? r : -r;
}

/** Deterministic arccosine in [0, pi]: bit-identical on every engine (fdlibm; < 1 ulp). |x| > 1 gives NaN. */
export function acos(x: number): number {
  const hx = highWord(x);
  const ix = hx & 0x7fffffff;
  if (ix >= 0x3ff00000) {
    // |x| >= 1
    if (((ix - 0x3ff00000) | lowWord(x)) === 0) return hx > 0 ? 0 : PI + 2 * PIO2_LO; // acos(1) = 0, acos(-1) = pi
    return Number.NaN; // |x| > 1 or NaN
  }
  if (ix < 0x3fe00000) {
    // |x| < 0.5
    if (ix <= 0x3c600000) return PIO2_HI + PIO2_LO; // |x| < 2^-57
    const z = x * x;
    return PIO2_HI - (x - (PIO2_LO - x * (p(z) / q(z))));
  }
  if (hx < 0) {
    // x < -0.5
    const z = (1 + x) * 0.5;
    const s = Math.sqrt(z);
    const w = (p(z) / q(z)) * s - PIO2_LO;
    return PI - 2 * (s + w);
  }
  // x > 0.5
  const z = (1 - x) * 0.5;
  const s = Math.sqrt(z);
  const df = withLowWord(s, 0);
  const c = (z - df * df) / (s + df);
  const w = (p(z) / q(z)) * s + c;
  return 2 * (df + w);
}
