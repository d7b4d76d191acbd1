// sin and cos, correct for every double: reduce to [-pi/4, pi/4], then the kernel by quadrant.
// Ported from fdlibm 5.3 s_sin.c and s_cos.c (http://www.netlib.org/fdlibm), as in V8 src/base/ieee754.cc.
//
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

import { highWord } from './bits.ts';
import { kernelCos, kernelSin } from './kernelTrig.ts';
import { remPio2 } from './remPio2.ts';

const y = new Float64Array(2);

/** Deterministic sine: bit-identical on every engine (fdlibm; < 1 ulp). sin(+-0) = +-0, sin(+-Inf) = NaN. */
export function sin(x: number): number {
  const ix = highWord(x) & 0x7fffffff;
  if (ix <= 0x3fe921fb) return kernelSin(x, 0, 0); // |x| ~<= pi/4
  if (ix >= 0x7ff00000) return x - x; // Inf or NaN
  const n = remPio2(x, y);
  switch (n & 3) {
    case 0:
      return kernelSin(y[0]!, y[1]!, 1);
    case 1:
      return kernelCos(y[0]!, y[1]!);
    case 2:
      return -kernelSin(y[0]!, y[1]!, 1);
    default:
      return -kernelCos(y[0]!, y[1]!);
  }
}

/** Deterministic cosine: bit-identical on every engine (fdlibm; < 1 ulp). cos(+-Inf) = NaN. */
export function cos(x: number): number {
  const ix = highWord(x) & 0x7fffffff;
  if (ix <= 0x3fe921fb) return kernelCos(x, 0); // |x| ~<= pi/4
  if (ix >= 0x7ff00000) return x - x; // Inf or NaN
  const n = remPio2(x, y);
  switch (n & 3) {
    case 0:
      return kernelCos(y[0]!, y[1]!);
    case 1:
      return -kernelSin(y[0]!, y[1]!, 1);
    case 2:
      return -kernelCos(y[0]!, y[1]!);
    default:
      return kernelSin(y[0]!, y[1]!, 1);
  }
}

/**
 * cos(x) into out[o] and sin(x) into out[o + 1], the very doubles cos and sin return, with one argument
 * reduction and no double returned (a call that returns one V8 does not inline makes a new heap number).
 */
export function sincosInto(x: number, out: Float64Array, o: number): void {
  const ix = highWord(x) & 0x7fffffff;
  if (ix <= 0x3fe921fb) {
    out[o] = kernelCos(x, 0);
    out[o + 1] = kernelSin(x, 0, 0);
    return;
  }
  if (ix >= 0x7ff00000) {
    out[o] = x - x;
    out[o + 1] = x - x;
    return;
  }
  const n = remPio2(x, y);
  const y0 = y[0]!;
  const y1 = y[1]!;
  switch (n & 3) {
    case 0:
      out[o] = kernelCos(y0, y1);
      out[o + 1] = kernelSin(y0, y1, 1);
      break;
    case 1:
      out[o] = -kernelSin(y0, y1, 1);
      out[o + 1] = kernelCos(y0, y1);
      break;
    case 2:
      out[o] = -kernelCos(y0, y1);
      out[o + 1] = -kernelSin(y0, y1, 1);
      break;
    default:
      out[o] = kernelSin(y0, y1, 1);
      out[o + 1] = -kernelCos(y0, y1);
  }
}
