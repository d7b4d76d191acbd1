// Payne-Hanek reduction for huge arguments: x mod pi/2 from 2/pi stored to 1584 bits.
// Ported from fdlibm 5.3 k_rem_pio2.c (http://www.netlib.org/fdlibm), the version V8 carries in
// src/base/ieee754.cc and Node 20 runs under Math.sin/Math.cos. Specialised to prec = 2 (jk = 4), the
// precision fdlibm's e_rem_pio2.c asks for (FreeBSD msun passes 1, which can differ in the last bit).
//
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

import { scalbn } from './bits.ts';

// 2/pi in 24-bit chunks, 396 hex digits (fdlibm e_rem_pio2.c two_over_pi[]).
const TWO_OVER_PI = Int32Array.of(
  0xa2f983,
  0x6e4e44,
  0x1529fc,
  0x2757d1,
  0xf534dd,
  0xc0db62,
  0x95993c,
  0x439041,
  0xfe5163,
  0xabdebb,
  0xc561b7,
  0x246e3a,
  0x424dd2,
  0xe00649,
  0x2eea09,
  0xd1921c,
  0xfe1deb,
  0x1cb129,
  0xa73ee8,
  0x8235f5,
  0x2ebb44,
  0x84e99c,
  0x7026b4,
  0x5f7e41,
  0x3991d6,
  0x398353,
  0x39f49c,
  0x845f8b,
  0xbdf928,
  0x3b1ff8,
  0x97ffde,
  0x05980f,
  0xef2f11,
  0x8b5a0a,
  0x6d1f6d,
  0x367ecf,
  0x27cb09,
  0xb74f46,
  0x3f669e,
  0x5fea2d,
  0x7527ba,
  0xc7ebe5,
  0xf17b3d,
  0x0739f7,
  0x8a5292,
  0xea6bfb,
  0x5fb11f,
  0x8d5d08,
  0x560330,
  0x46fc7b,
  0x6babf0,
  0xcfbc20,
  0x9af436,
  0x1da9e3,
  0x91615e,
  0xe61b08,
  0x659985,
  0x5f14a0,
  0x68408d,
  0xffd880,
  0x4d7327,
  0x310606,
  0x1556ca,
  0x73a8c9,
  0x60e27b,
  0xc08c6b,
);

// pi/2 cut into 24-bit chunks (fdlibm k_rem_pio2.c PIo2[]).
const PIO2 = Float64Array.of(
  1.570796251296997, // 0x3FF921FB, 0x40000000
  7.549789415861596e-8, // 0x3E74442D, 0x00000000
  5.390302529957765e-15, // 0x3CF84698, 0x80000000
  3.282003415807913e-22, // 0x3B78CC51, 0x60000000
  1.270655753080676e-29, // 0x39F01B83, 0x80000000
  1.2293330898111133e-36, // 0x387A2520, 0x40000000
  2.7337005381646456e-44, // 0x36E38222, 0x80000000
  2.1674168387780482e-51, // 0x3569F31D, 0x00000000
);

const TWO24 = 1.6777216e7; // 2^24, 0x41700000 00000000
const TWON24 = 5.9604644775390625e-8; // 2^-24, 0x3E700000 00000000
const JK = 4; // fdlibm init_jk[prec = 2]: initial number of 2/pi terms
const JP = JK;

// Work arrays, reused (fdlibm's automatic arrays of 20).
const iq = new Int32Array(20);
const f = new Float64Array(20);
const fq = new Float64Array(20);
const q = new Float64Array(20);

/**
 * x[0..nx-1]: 24-bit chunks of |input| scaled so x[0] * 2^e0 matches it to 24 bits. Writes the reduced
 * argument as y[0] + y[1] (|y| <= pi/4) and returns the quadrant count mod 8.
 */
export function kernelRemPio2(x: Float64Array, y: Float64Array, e0: number, nx: number): number {
  const jx = nx - 1;
  let jv = ((e0 - 3) / 24) | 0; // C integer division truncates
  if (jv < 0) jv = 0;
  let q0 = e0 - 24 * (jv + 1);

  // f[0..jx+jk] = ipio2[jv-jx .. jv+jk], zero before the table starts.
  for (let i = 0, j = jv - jx; i <= jx + JK; i++, j++) f[i] = j < 0 ? 0 : TWO_OVER_PI[j]!;

  for (let i = 0; i <= JK; i++) {
    let fw = 0;
    for (let j = 0; j <= jx; j++) fw += x[j]! * f[jx + i - j]!;
    q[i] = fw;
  }

  let jz = JK;
  let z = 0;
  let n = 0;
  let ih = 0;
  for (;;) {
    // Distill q[] into iq[], most significant last.
    z = q[jz]!;
    for (let i = 0, j = jz; j > 0; i++, j--) {
      const fw = (TWON24 * z) | 0;
      iq[i] = (z - TWO24 * fw) | 0;
      z = q[j - 1]! + fw;
    }

    z = scalbn(z, q0);
    z -= 8 * Math.floor(z * 0.125); // trim off the integer part >= 8 (floor is exact)
    n = z | 0;
    z -= n;
    ih = 0;
    if (q0 > 0) {
      // iq[jz-1] holds the low bits of n
      const i = iq[jz - 1]! >> (24 - q0);
      n += i;
      iq[jz - 1] = iq[jz - 1]! - (i << (24 - q0));
      ih = iq[jz - 1]! >> (23 - q0);
    } else if (q0 === 0) {
      ih = iq[jz - 1]! >> 23;
    } else if (z >= 0.5) {
      ih = 2;
    }

    if (ih > 0) {
      // fraction >= 0.5: take 1 - fraction and count one more quadrant
      n += 1;
      let carry = 0;
      for (let i = 0; i < jz; i++) {
        const j = iq[i]!;
        if (carry === 0) {
          if (j !== 0) {
            carry = 1;
            iq[i] = 0x1000000 - j;
          }
        } else {
          iq[i] = 0xffffff - j;
        }
      }
      if (q0 === 1) iq[jz - 1] = iq[jz - 1]! & 0x7fffff;
      else if (q0 === 2) iq[jz - 1] = iq[jz - 1]! & 0x3fffff;
      if (ih === 2) {
        z = 1 - z;
        if (carry !== 0) z -= scalbn(1, q0);
      }
    }

    // Total cancellation so far: bring in more terms of 2/pi and start over.
    if (z === 0) {
      let j = 0;
      for (let i = jz - 1; i >= JK; i--) j |= iq[i]!;
      if (j === 0) {
        let k = 1;
        while (JK >= k && iq[JK - k] === 0) k++;
        for (let i = jz + 1; i <= jz + k; i++) {
          f[jx + i] = TWO_OVER_PI[jv + i]!;
          let fw = 0;
          for (let jj = 0; jj <= jx; jj++) fw += x[jj]! * f[jx + i - jj]!;
          q[i] = fw;
        }
        jz += k;
        continue;
      }
    }
    break;
  }

  // Chop off zero terms, or split the last one into 24-bit chunks.
  if (z === 0) {
    jz -= 1;
    q0 -= 24;
    while (iq[jz] === 0) {
      jz--;
      q0 -= 24;
    }
  } else {
    z = scalbn(z, -q0);
    if (z >= TWO24) {
      const fw = (TWON24 * z) | 0;
      iq[jz] = (z - TWO24 * fw) | 0;
      jz += 1;
      q0 += 24;
      iq[jz] = fw;
    } else {
      iq[jz] = z | 0;
    }
  }

  // Integer chunks back to doubles.
  let fw = scalbn(1, q0);
  for (let i = jz; i >= 0; i--) {
    q[i] = fw * iq[i]!;
    fw *= TWON24;
  }

  // fq = PIo2[0..jp] * q[jz..0]
  for (let i = jz; i >= 0; i--) {
    let s = 0;
    for (let k = 0; k <= JP && k <= jz - i; k++) s += PIO2[k]! * q[i + k]!;
    fq[jz - i] = s;
  }

  // Compress fq[] into y[0] + y[1] (fdlibm's prec 1/2 branch).
  let s = 0;
  for (let i = jz; i >= 0; i--) s += fq[i]!;
  y[0] = ih === 0 ? s : -s;
  s = fq[0]! - s;
  for (let i = 1; i <= jz; i++) s += fq[i]!;
  y[1] = ih === 0 ? s : -s;
  return n & 7;
}
