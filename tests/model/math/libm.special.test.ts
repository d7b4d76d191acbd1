// Special values: signed zeros, infinities, NaN, subnormals, exact cases and quadrant signs, each checked
// against the value IEEE/ECMAScript prescribes (not against Math.*), plus the bit helpers.
import { describe, expect, it } from 'vitest';
import { fromWords, highWord, lowWord, scalbn, withLowWord } from '../../../src/model/math/libm/bits.ts';
import { acos, asin, atan, atan2, cos, exp, log, sin } from '../../../src/model/math/libm.ts';
import { nudge, sqrtSumSquaresErrorUlps, ulpDistance } from './support/libm.ts';

const INF = Number.POSITIVE_INFINITY;
const NAN = Number.NaN;
const MIN_SUB = 5e-324;
const same = (a: number, b: number) => expect(Object.is(a, b), `${a} vs ${b}`).toBe(true);

describe('sin and cos', () => {
  it('keep the sign of zero and give NaN for NaN and infinities', () => {
    same(sin(0), 0);
    same(sin(-0), -0);
    same(cos(0), 1);
    same(cos(-0), 1);
    for (const x of [NAN, INF, -INF]) {
      expect(sin(x)).toBeNaN();
      expect(cos(x)).toBeNaN();
    }
  });

  it('return tiny and subnormal arguments unchanged (sin) or 1 (cos)', () => {
    for (const x of [MIN_SUB, -MIN_SUB, 2.2250738585072014e-308, 1e-20, -(2 ** -28)]) {
      same(sin(x), x);
      same(cos(x), 1);
    }
  });

  it('are odd and even, and within an ulp of the exact values at multiples of pi/6', () => {
    for (const x of [0.1, 1, 2, 10, 1e6, 1e22, 1e300]) {
      same(sin(-x), -sin(x));
      same(cos(-x), cos(x));
    }
    expect(ulpDistance(sin(Math.PI / 6), 0.5)).toBeLessThanOrEqual(1);
    expect(ulpDistance(cos(Math.PI / 3), 0.5)).toBeLessThanOrEqual(1);
    same(sin(Math.PI / 2), 1);
    same(cos(Math.PI), -1);
    // sin(fl(pi)) = pi - fl(pi) to double precision: the reduction keeps the 1.2e-16 tail
    same(sin(Math.PI), 1.2246467991473532e-16);
  });

  it('reduce huge arguments exactly (Payne-Hanek)', () => {
    // sin(1e22) = -0.8522008497671888017727... (correctly rounded: -0.8522008497671888)
    same(sin(1e22), -0.8522008497671888);
    // Largest double, reference from exact reduction: sin = 0.00496195478918406...
    expect(ulpDistance(sin(Number.MAX_VALUE), 0.004961954789184062)).toBeLessThanOrEqual(1);
    const s = sin(2 ** 1000);
    const c = cos(2 ** 1000);
    expect(Math.abs(s * s + c * c - 1)).toBeLessThan(4e-16);
  });
});

describe('exp', () => {
  it('is exact where IEEE says so and handles the ends of the range', () => {
    same(exp(0), 1);
    same(exp(-0), 1);
    same(exp(1), Math.E); // correctly rounded e (V8's special case)
    same(exp(INF), INF);
    same(exp(-INF), 0);
    expect(exp(NAN)).toBeNaN();
    same(exp(709.79), INF); // above ln(MAX_VALUE)
    same(exp(-746), 0); // below ln(MIN_SUB / 2)
    same(exp(MIN_SUB), 1);
    same(exp(-MIN_SUB), 1);
  });

  it('reaches the subnormal range and the top of the finite range', () => {
    const tiny = exp(-740);
    expect(tiny).toBeGreaterThan(0);
    expect(tiny).toBeLessThan(2.2250738585072014e-308);
    expect(exp(709.78)).toBeLessThan(INF);
    expect(exp(709.78)).toBeGreaterThan(1.7e308);
  });
});

describe('log', () => {
  it('is exact at 1 and powers of two, infinite at 0, NaN below', () => {
    same(log(1), 0);
    same(log(0), -INF);
    same(log(-0), -INF);
    same(log(INF), INF);
    expect(log(-1)).toBeNaN();
    expect(log(-INF)).toBeNaN();
    expect(log(-MIN_SUB)).toBeNaN();
    expect(log(NAN)).toBeNaN();
    same(log(2), Math.LN2);
    same(log(Math.E), 1);
    expect(ulpDistance(log(1024), 10 * Math.LN2)).toBeLessThanOrEqual(1);
  });

  it('handles subnormals: log(5e-324) = -1074 ln 2', () => {
    // -744.4400719213812 is -1074 * ln 2 correctly rounded
    same(log(MIN_SUB), -744.4400719213812);
    expect(ulpDistance(log(2 ** -1060), -1060 * Math.LN2)).toBeLessThanOrEqual(1);
  });
});

describe('atan and atan2', () => {
  it('atan: odd, +-pi/2 at infinity, x for tiny x', () => {
    same(atan(0), 0);
    same(atan(-0), -0);
    same(atan(INF), Math.PI / 2);
    same(atan(-INF), -Math.PI / 2);
    same(atan(1), Math.PI / 4);
    same(atan(1e-300), 1e-300);
    expect(atan(NAN)).toBeNaN();
  });

  it('atan2: signed zeros and infinities pick the quadrant (ECMAScript 21.3.2.8)', () => {
    same(atan2(0, 0), 0);
    same(atan2(-0, 0), -0);
    same(atan2(0, -0), Math.PI);
    same(atan2(-0, -0), -Math.PI);
    same(atan2(0, -1), Math.PI);
    same(atan2(-0, -1), -Math.PI);
    same(atan2(0, 1), 0);
    same(atan2(-0, 1), -0);
    same(atan2(1, 0), Math.PI / 2);
    same(atan2(-1, -0), -Math.PI / 2);
    same(atan2(INF, INF), Math.PI / 4);
    same(atan2(-INF, INF), -Math.PI / 4);
    same(atan2(INF, -INF), (3 * Math.PI) / 4);
    same(atan2(-INF, -INF), (-3 * Math.PI) / 4);
    same(atan2(1, INF), 0);
    same(atan2(-1, INF), -0);
    same(atan2(1, -INF), Math.PI);
    same(atan2(-1, -INF), -Math.PI);
    same(atan2(INF, 1), Math.PI / 2);
    same(atan2(-INF, -1), -Math.PI / 2);
    expect(atan2(NAN, 1)).toBeNaN();
    expect(atan2(1, NAN)).toBeNaN();
    expect(atan2(NAN, NAN)).toBeNaN();
  });

  it('atan2: one result per quadrant, with the right sign, and an underflowing ratio keeps its sign', () => {
    expect(atan2(1, 1)).toBeCloseTo(Math.PI / 4, 15);
    expect(atan2(1, -1)).toBeCloseTo((3 * Math.PI) / 4, 15);
    expect(atan2(-1, -1)).toBeCloseTo((-3 * Math.PI) / 4, 15);
    expect(atan2(-1, 1)).toBeCloseTo(-Math.PI / 4, 15);
    same(atan2(-1e-300, 1e300), -0);
    same(atan2(1e-300, 1e300), 0);
    same(atan2(1e-300, -1e300), Math.PI);
    same(atan2(MIN_SUB, 1), MIN_SUB);
  });
});

describe('asin and acos', () => {
  it('exact ends, NaN outside [-1, 1]', () => {
    same(asin(1), Math.PI / 2);
    same(asin(-1), -Math.PI / 2);
    same(asin(0), 0);
    same(asin(-0), -0);
    same(acos(1), 0);
    same(acos(-1), Math.PI);
    same(acos(0), Math.PI / 2);
    same(acos(-0), Math.PI / 2);
    for (const x of [nudge(1, 1), -nudge(1, 1), 2, INF, -INF, NAN]) {
      expect(asin(x)).toBeNaN();
      expect(acos(x)).toBeNaN();
    }
  });

  it('tiny and subnormal arguments', () => {
    same(asin(MIN_SUB), MIN_SUB);
    same(asin(-1e-20), -1e-20);
    same(acos(MIN_SUB), Math.PI / 2);
    expect(ulpDistance(asin(0.5), Math.PI / 6)).toBeLessThanOrEqual(1);
    expect(ulpDistance(acos(0.5), Math.PI / 3)).toBeLessThanOrEqual(1);
  });
});

describe('bit helpers', () => {
  it('read and write the words of a double (little-endian layout)', () => {
    expect(highWord(1)).toBe(0x3ff00000);
    expect(lowWord(1)).toBe(0);
    expect(highWord(-2)).toBe(0xc0000000 | 0);
    expect(lowWord(MIN_SUB)).toBe(1);
    same(fromWords(0x400921fb, 0x54442d18), Math.PI);
    same(withLowWord(Math.PI, 0), fromWords(0x400921fb, 0));
  });

  it('scalbn is exact, and rounds once into the subnormal range', () => {
    same(scalbn(1, 1023), 2 ** 1023);
    same(scalbn(1, 1024), INF);
    same(scalbn(1, -1074), MIN_SUB);
    same(scalbn(3, -1075), 2 * MIN_SUB); // 1.5 * MIN_SUB ties to even
    same(scalbn(2 ** 1000, -2000), 2 ** -1000);
    same(scalbn(-0, 50), -0);
  });

  it('the exact-norm oracle sees a 2-ulp error', () => {
    expect(sqrtSumSquaresErrorUlps(5, [3, 4])).toBe(0);
    expect(sqrtSumSquaresErrorUlps(nudge(5, 2), [3, 4])).toBe(2);
    expect(sqrtSumSquaresErrorUlps(nudge(5, -3), [4, 3])).toBe(-3);
  });
});
