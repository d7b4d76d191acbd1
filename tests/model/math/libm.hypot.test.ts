// hypot2/3/4 against the exact sqrt of the exact sum of squares (integer arithmetic), 100k seeded inputs each.
// Bound: n squares and n - 1 additions each round once, so the sum is within ~(n/2) ulp after the sqrt
// halves its relative error, plus 0.5 ulp for rounding the sqrt: 1.5 / 2 / 2.5 ulp for n = 2 / 3 / 4.
// Math.hypot is no reference here: V8's scaled, compensated version was measured up to ~1.8 ulp off.
import { describe, expect, it } from 'vitest';
import { hypot2, hypot3, hypot4 } from '../../../src/model/math/libm.ts';
import { Doubles, sqrtSumSquaresErrorUlps } from './support/libm.ts';

const N = 100_000;

const cases = [
  { name: 'hypot2', n: 2, f: (a: number[]) => hypot2(a[0]!, a[1]!) },
  { name: 'hypot3', n: 3, f: (a: number[]) => hypot3(a[0]!, a[1]!, a[2]!) },
  { name: 'hypot4', n: 4, f: (a: number[]) => hypot4(a[0]!, a[1]!, a[2]!, a[3]!) },
];
const ranges: Record<string, (g: Doubles) => number> = {
  '[-10, 10]': (g) => g.uniform(-10, 10),
  '|x| log-uniform 1e-100..1e100': (g) => g.logUniform(-100, 100),
};

describe('hypot as sqrt of a sum of squares', () => {
  let seed = 777;
  for (const c of cases) {
    for (const [rangeName, gen] of Object.entries(ranges)) {
      const mySeed = seed++;
      it(`${c.name}, ${rangeName}: within ${c.n / 2 + 0.5} ulp of the exact norm`, () => {
        const g = new Doubles(mySeed);
        let worst = 0;
        let worstArgs: number[] = [];
        for (let i = 0; i < N; i++) {
          const a = Array.from({ length: c.n }, () => gen(g));
          const e = Math.abs(sqrtSumSquaresErrorUlps(c.f(a), a));
          if (e > worst) {
            worst = e;
            worstArgs = a;
          }
        }
        expect(worst, `worst input ${worstArgs.join(', ')}`).toBeLessThanOrEqual(c.n / 2 + 0.5);
      });
    }
  }

  it('special values follow Math.hypot: zeros, infinities over NaN, NaN otherwise', () => {
    expect(Object.is(hypot2(-0, -0), 0)).toBe(true);
    expect(Object.is(hypot3(-0, 0, -0), 0)).toBe(true);
    expect(hypot2(3, 4)).toBe(5);
    expect(hypot3(2, 3, 6)).toBe(7);
    expect(hypot4(1, 1, 1, 1)).toBe(2);
    expect(hypot2(-Infinity, Number.NaN)).toBe(Infinity);
    expect(hypot3(Number.NaN, 1, Infinity)).toBe(Infinity);
    expect(hypot4(0, Number.NaN, 0, -Infinity)).toBe(Infinity);
    expect(hypot2(Number.NaN, 1)).toBeNaN();
    expect(hypot4(1, 2, 3, Number.NaN)).toBeNaN();
    expect(hypot3(-Infinity, 0, 1)).toBe(Infinity);
  });

  it('documented range limit: squares that overflow give Infinity where Math.hypot rescales', () => {
    expect(hypot2(1e200, 1)).toBe(Infinity);
    expect(Math.hypot(1e200, 1)).toBe(1e200);
  });
});
