// Argument reduction for sin/cos: x - n*pi/2 as y[0] + y[1] with |y| <= pi/4, n returned.
// Ported from fdlibm 5.3 e_rem_pio2.c (http://www.netlib.org/fdlibm), the version V8 carries in
// src/base/ieee754.cc (what Node 20 runs). FreeBSD msun later rewrote the medium range; this keeps the
// fdlibm steps so results stay bit-identical to Node's Math.sin/Math.cos.
//
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

import { fromWords, highWord, lowWord } from './bits.ts';
import { kernelRemPio2 } from './kernelRemPio2.ts';

// High words of n*pi/2 for n = 1..32: an argument this close to a multiple may cancel (fdlibm npio2_hw[]).
const NPIO2_HW = Int32Array.of(
  0x3ff921fb,
  0x400921fb,
  0x4012d97c,
  0x401921fb,
  0x401f6a7a,
  0x4022d97c,
  0x4025fdbb,
  0x402921fb,
  0x402c463a,
  0x402f6a7a,
  0x4031475c,
  0x4032d97c,
  0x40346b9c,
  0x4035fdbb,
  0x40378fdb,
  0x403921fb,
  0x403ab41b,
  0x403c463a,
  0x403dd85a,
  0x403f6a7a,
  0x40407e4c,
  0x4041475c,
  0x4042106c,
  0x4042d97c,
  0x4043a28c,
  0x40446b9c,
  0x404534ac,
  0x4045fdbb,
  0x4046c6cb,
  0x40478fdb,
  0x404858eb,
  0x404921fb,
);

// pi/2 split into 33-bit pieces and tails (fdlibm e_rem_pio2.c).
const INVPIO2 = 0.6366197723675814; // 53 bits of 2/pi, 0x3FE45F30 6DC9C883
const PIO2_1 = 1.5707963267341256; // first 33 bits of pi/2, 0x3FF921FB 54400000
const PIO2_1T = 6.077100506506192e-11; // pi/2 - PIO2_1, 0x3DD0B461 1A626331
const PIO2_2 = 6.077100506303966e-11; // second 33 bits, 0x3DD0B461 1A600000
const PIO2_2T = 2.0222662487959506e-21; // pi/2 - (PIO2_1 + PIO2_2), 0x3BA3198A 2E037073
const PIO2_3 = 2.0222662487111665e-21; // third 33 bits, 0x3BA3198A 2E000000
const PIO2_3T = 8.4784276603689e-32; // pi/2 - (PIO2_1 + PIO2_2 + PIO2_3), 0x397B839A 252049C1
const TWO24 = 1.6777216e7; // 2^24

const tx = new Float64Array(3);

/** Writes x - n*pi/2 into y[0] + y[1] and returns n (its low bits pick the quadrant). NaN/Inf give NaN. */
export function remPio2(x: number, y: Float64Array): number {
  const hx = highWord(x);
  const ix = hx & 0x7fffffff;
  if (ix <= 0x3fe921fb) {
    // |x| ~<= pi/4: nothing to reduce
    y[0] = x;
    y[1] = 0;
    return 0;
  }
  if (ix < 0x4002d97c) {
    // |x| < 3pi/4: n = +-1
    if (hx > 0) {
      let z = x - PIO2_1;
      if (ix !== 0x3ff921fb) {
        // 33 + 53 bits of pi/2 suffice
        const y0 = z - PIO2_1T;
        y[0] = y0;
        y[1] = z - y0 - PIO2_1T;
      } else {
        // near pi/2: 33 + 33 + 53 bits
        z -= PIO2_2;
        const y0 = z - PIO2_2T;
        y[0] = y0;
        y[1] = z - y0 - PIO2_2T;
      }
      return 1;
    }
    let z = x + PIO2_1;
    if (ix !== 0x3ff921fb) {
      const y0 = z + PIO2_1T;
      y[0] = y0;
      y[1] = z - y0 + PIO2_1T;
    } else {
      z += PIO2_2;
      const y0 = z + PIO2_2T;
      y[0] = y0;
      y[1] = z - y0 + PIO2_2T;
    }
    return -1;
  }
  if (ix <= 0x413921fb) {
    // |x| ~<= 2^19 * pi/2: Cody-Waite with up to three pieces of pi/2
    const t = Math.abs(x); // exact
    const n = (t * INVPIO2 + 0.5) | 0;
    const fn = n;
    let r = t - fn * PIO2_1;
    let w = fn * PIO2_1T; // first round good to 85 bits
    let y0: number;
    if (n < 32 && ix !== NPIO2_HW[n - 1]) {
      y0 = r - w; // no cancellation possible
    } else {
      const j = ix >> 20;
      y0 = r - w;
      let i = j - ((highWord(y0) >> 20) & 0x7ff);
      if (i > 16) {
        // second iteration, good to 118 bits
        let tt = r;
        w = fn * PIO2_2;
        r = tt - w;
        w = fn * PIO2_2T - (tt - r - w);
        y0 = r - w;
        i = j - ((highWord(y0) >> 20) & 0x7ff);
        if (i > 49) {
          // third iteration, 151 bits, covers all cases
          tt = r;
          w = fn * PIO2_3;
          r = tt - w;
          w = fn * PIO2_3T - (tt - r - w);
          y0 = r - w;
        }
      }
    }
    const y1 = r - y0 - w;
    if (hx < 0) {
      y[0] = -y0;
      y[1] = -y1;
      return -n;
    }
    y[0] = y0;
    y[1] = y1;
    return n;
  }
  if (ix >= 0x7ff00000) {
    // Inf or NaN
    y[0] = x - x;
    y[1] = y[0]!;
    return 0;
  }
  // Large |x|: cut scalbn(|x|, -e0) into three 24-bit chunks and hand them to Payne-Hanek.
  const e0 = (ix >> 20) - 1046; // ilogb(x) - 23
  let z = fromWords(ix - (e0 << 20), lowWord(x));
  for (let i = 0; i < 2; i++) {
    const chunk = z | 0; // z < 2^24 here
    tx[i] = chunk;
    z = (z - chunk) * TWO24;
  }
  tx[2] = z;
  let nx = 3;
  while (tx[nx - 1] === 0) nx--; // skip zero terms
  const n = kernelRemPio2(tx, y, e0, nx);
  if (hx < 0) {
    y[0] = -y[0]!;
    y[1] = -y[1]!;
    return -n;
  }
  return n;
}
