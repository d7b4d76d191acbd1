// atan and atan2. atan reduces |x| to one of five intervals around atan(0), atan(1/2), atan(1),
// atan(3/2), atan(Inf) and sums an odd polynomial; atan2 handles signs, zeros and infinities around it.
// Ported from fdlibm 5.3 s_atan.c and e_atan2.c (http://www.netlib.org/fdlibm; FreeBSD msun carries the
// same code), as in V8 src/base/ieee754.cc (what Node 20 runs for Math.atan/Math.atan2).
//
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

import { highWord, lowWord } from './bits.ts';

// atan(0.5), atan(1), atan(1.5), atan(Inf) as hi + lo (fdlibm s_atan.c atanhi[], atanlo[]).
const ATAN_HI = Float64Array.of(
  0.4636476090008061, // 0x3FDDAC67 0561BB4F
  0.7853981633974483, // 0x3FE921FB 54442D18
  0.982793723247329, // 0x3FEF730B D281F69B
  1.5707963267948966, // 0x3FF921FB 54442D18
);
const ATAN_LO = Float64Array.of(
  2.2698777452961687e-17, // 0x3C7A2B7F 222F65E2
  3.061616997868383e-17, // 0x3C81A626 33145C07
  1.3903311031230998e-17, // 0x3C700788 7AF0CBBD
  6.123233995736766e-17, // 0x3C91A626 33145C07
);
// Odd polynomial coefficients (fdlibm s_atan.c aT[]).
const AT0 = 0.3333333333333293; // 0x3FD55555 5555550D
const AT1 = -0.19999999999876483; // 0xBFC99999 9998EBC4
const AT2 = 0.14285714272503466; // 0x3FC24924 920083FF
const AT3 = -0.11111110405462356; // 0xBFBC71C6 FE231671
const AT4 = 0.09090887133436507; // 0x3FB745CD C54C206E
const AT5 = -0.0769187620504483; // 0xBFB3B0F2 AF749A6D
const AT6 = 0.06661073137387531; // 0x3FB10D66 A0D03D51
const AT7 = -0.058335701337905735; // 0xBFADDE2D 52DEFD9A
const AT8 = 0.049768779946159324; // 0x3FA97B4B 24760DEB
const AT9 = -0.036531572744216916; // 0xBFA2B444 2C6A6C2F
const AT10 = 0.016285820115365782; // 0x3F90AD3A E322DA11

/** Deterministic arctangent: bit-identical on every engine (fdlibm; < 1 ulp). atan(+-Inf) = +-pi/2. */
export function atan(x: number): number {
  const hx = highWord(x);
  const ix = hx & 0x7fffffff;
  if (ix >= 0x44100000) {
    // |x| >= 2^66
    if (Number.isNaN(x)) return x + x; // NaN
    return hx > 0 ? ATAN_HI[3]! + ATAN_LO[3]! : -ATAN_HI[3]! - ATAN_LO[3]!;
  }
  let id: number;
  let t = x;
  if (ix < 0x3fdc0000) {
    // |x| < 0.4375
    if (ix < 0x3e400000) return x; // |x| < 2^-27
    id = -1;
  } else {
    t = Math.abs(x); // exact
    if (ix < 0x3ff30000) {
      // |x| < 1.1875
      if (ix < 0x3fe60000) {
        // 7/16 <= |x| < 11/16
        id = 0;
        t = (2 * t - 1) / (2 + t);
      } else {
        // 11/16 <= |x| < 19/16
        id = 1;
        t = (t - 1) / (t + 1);
      }
    } else if (ix < 0x40038000) {
      // |x| < 2.4375
      id = 2;
      t = (t - 1.5) / (1 + 1.5 * t);
    } else {
      // 2.4375 <= |x| < 2^66
      id = 3;
      t = -1 / t;
    }
  }
  const z = t * t;
  const w = z * z;
  // Sum aT[i] z^(i+1) as odd and even parts.
  const s1 = z * (AT0 + w * (AT2 + w * (AT4 + w * (AT6 + w * (AT8 + w * AT10)))));
  const s2 = w * (AT1 + w * (AT3 + w * (AT5 + w * (AT7 + w * AT9))));
  if (id < 0) return t - t * (s1 + s2);
  const r = ATAN_HI[id]! - (t * (s1 + s2) - ATAN_LO[id]! - t);
  return hx < 0 ? -r : r;
}

const PI_O_4 = 0.7853981633974483; // 0x3FE921FB 54442D18
const PI_O_2 = 1.5707963267948966; // 0x3FF921FB 54442D18
const PI = Math.PI; // 0x400921FB 54442D18
const PI_LO = 1.2246467991473532e-16; // pi - PI, 0x3CA1A626 33145C07

/**
 * Deterministic atan2(y, x) in [-pi, pi]: bit-identical on every engine (fdlibm; < 1 ulp), with the
 * IEEE/ECMAScript special cases (signed zeros pick the quadrant: atan2(+-0, -0) = +-pi, atan2(+-0, +0) = +-0).
 */
export function atan2(y: number, x: number): number {
  if (Number.isNaN(x) || Number.isNaN(y)) return x + y; // NaN
  const hx = highWord(x);
  const lx = lowWord(x);
  const ix = hx & 0x7fffffff;
  const hy = highWord(y);
  const ly = lowWord(y);
  const iy = hy & 0x7fffffff;
  if (((hx - 0x3ff00000) | lx) === 0) return atan(y); // x = 1
  const m = ((hy >>> 31) & 1) | ((hx >>> 30) & 2); // 2 * sign(x) + sign(y)

  if ((iy | ly) === 0) {
    // y = +-0
    if (m < 2) return y; // atan2(+-0, +anything) = +-0
    return m === 2 ? PI : -PI; // atan2(+-0, -anything) = +-pi
  }
  if ((ix | lx) === 0) return hy < 0 ? -PI_O_2 : PI_O_2; // x = +-0

  if (ix === 0x7ff00000) {
    // x = +-Inf
    if (iy === 0x7ff00000) {
      if (m === 0) return PI_O_4;
      if (m === 1) return -PI_O_4;
      if (m === 2) return 3 * PI_O_4;
      return -3 * PI_O_4;
    }
    if (m === 0) return 0;
    if (m === 1) return -0;
    if (m === 2) return PI;
    return -PI;
  }
  if (iy === 0x7ff00000) return hy < 0 ? -PI_O_2 : PI_O_2; // y = +-Inf

  const k = (iy - ix) >> 20;
  let z: number;
  let mm = m;
  if (k > 60) {
    // |y/x| > 2^60
    z = PI_O_2 + 0.5 * PI_LO;
    mm &= 1;
  } else if (hx < 0 && k < -60) {
    z = 0; // 0 > |y|/x > -2^-60
  } else {
    z = atan(Math.abs(y / x)); // abs keeps fdlibm's fabs: y/x may underflow to -0
  }
  if (mm === 0) return z;
  if (mm === 1) return -z;
  if (mm === 2) return PI - (z - PI_LO);
  return z - PI_LO - PI;
}
