// 100k seeded inputs per function and range: within 1 ulp of Math.* everywhere, and bit-identical to
// Math.* where Node's engine runs fdlibm itself (measured on Node 20.20, V8 11.3.244.8: 0 mismatches in
// every sweep below, including random bit patterns that reach the Payne-Hanek path).
import { describe, expect, it } from 'vitest';
import * as libm from '../../../src/model/math/libm.ts';
import { Doubles, sameValue, ulpDistance } from './support/libm.ts';

const N = 100_000;

// V8 11.3 implements Math.sin/cos/exp/log/atan/atan2/asin/acos with the same fdlibm code (src/base/ieee754.cc).
// Newer V8 moved sin/cos/log to other libraries, so bit identity is only claimed where it was measured.
const FDLIBM_ENGINE = process.versions.v8.startsWith('11.3.');

interface Sweep {
  name: string;
  mine: (a: number, b: number) => number;
  ref: (a: number, b: number) => number;
  args: number;
  ranges: Record<string, (g: Doubles) => number>;
}

const angle = (g: Doubles) => g.uniform(-2 * Math.PI, 2 * Math.PI);
/** sin and cos: joint angles, large arguments, tiny to huge magnitudes, and any bit pattern (Payne-Hanek). */
const trigRanges: Sweep['ranges'] = {
  'joint angles [-2pi, 2pi]': angle,
  '[-1e5, 1e5]': (g) => g.uniform(-1e5, 1e5),
  '|x| log-uniform 1e-10..1e300': (g) => g.logUniform(-10, 300),
  'any finite bits': (g) => g.finiteBits(),
};
const sweeps: Sweep[] = [
  {
    name: 'sin',
    mine: libm.sin,
    ref: Math.sin,
    args: 1,
    ranges: trigRanges,
  },
  {
    name: 'cos',
    mine: libm.cos,
    ref: Math.cos,
    args: 1,
    ranges: trigRanges,
  },
  {
    name: 'exp',
    mine: libm.exp,
    ref: Math.exp,
    args: 1,
    ranges: {
      '[-50, 50]': (g) => g.uniform(-50, 50),
      '[-746, 710]': (g) => g.uniform(-746, 710),
      '|x| log-uniform 1e-20..1': (g) => g.logUniform(-20, 0),
    },
  },
  {
    name: 'log',
    mine: libm.log,
    ref: Math.log,
    args: 1,
    ranges: {
      'log-uniform 1e-6..1e3': (g) => g.logUniform(-6, 3, true),
      'near 1': (g) => 1 + g.uniform(-1e-3, 1e-3),
      'any positive finite bits': (g) => Math.abs(g.finiteBits()),
    },
  },
  {
    name: 'atan',
    mine: libm.atan,
    ref: Math.atan,
    args: 1,
    ranges: {
      '[-10, 10]': (g) => g.uniform(-10, 10),
      'any finite bits': (g) => g.finiteBits(),
    },
  },
  {
    name: 'atan2',
    mine: libm.atan2,
    ref: Math.atan2,
    args: 2,
    ranges: {
      'y, x in [-10, 10]': (g) => g.uniform(-10, 10),
      'any finite bits': (g) => g.finiteBits(),
    },
  },
  {
    name: 'asin',
    mine: libm.asin,
    ref: Math.asin,
    args: 1,
    ranges: {
      '[-1, 1]': (g) => g.uniform(-1, 1),
      '1 - log-uniform 1e-16..0.5, signed': (g) => {
        const x = 1 - g.logUniform(-16, Math.log10(0.5), true);
        return g.u32() & 1 ? x : -x;
      },
    },
  },
  {
    name: 'acos',
    mine: libm.acos,
    ref: Math.acos,
    args: 1,
    ranges: {
      '[-1, 1]': (g) => g.uniform(-1, 1),
      '1 - log-uniform 1e-16..0.5, signed': (g) => {
        const x = 1 - g.logUniform(-16, Math.log10(0.5), true);
        return g.u32() & 1 ? x : -x;
      },
    },
  },
];

interface Tally {
  maxUlp: number;
  worst: number[];
  identical: number;
}

function run(s: Sweep, gen: (g: Doubles) => number, seed: number): Tally {
  const g = new Doubles(seed);
  const a = [0, 0];
  const t: Tally = { maxUlp: 0, worst: [], identical: 0 };
  for (let i = 0; i < N; i++) {
    for (let k = 0; k < s.args; k++) a[k] = gen(g);
    const [x, y] = a as [number, number];
    const ref = s.ref(x, y);
    const mine = s.mine(x, y);
    if (sameValue(mine, ref)) {
      t.identical++;
      continue;
    }
    const d = ulpDistance(mine, ref);
    if (d > t.maxUlp) {
      t.maxUlp = d;
      t.worst = a.slice(0, s.args);
    }
  }
  return t;
}

describe('libm against Math.* on seeded sweeps', () => {
  let seed = 20260;
  for (const s of sweeps) {
    describe(s.name, () => {
      for (const [rangeName, gen] of Object.entries(s.ranges)) {
        const mySeed = seed++;
        it(`${rangeName}: within 1 ulp of Math.${s.name}`, () => {
          const t = run(s, gen, mySeed);
          expect(t.maxUlp, `worst input ${t.worst.join(', ')}`).toBeLessThanOrEqual(1);
          if (FDLIBM_ENGINE) {
            // Measured: all 100k identical on V8 11.3 (fdlibm both sides).
            expect(t.identical).toBe(N);
          }
        });
      }
    });
  }
});

describe('sincosInto', () => {
  it('gives cos and sin bit for bit on every range of their sweeps, and at the special values', () => {
    const out = new Float64Array(2);
    let seed = 31337;
    for (const gen of Object.values(trigRanges)) {
      const g = new Doubles(seed++);
      for (let i = 0; i < N; i++) {
        const x = gen(g);
        libm.sincosInto(x, out, 0);
        if (!sameValue(out[0]!, libm.cos(x)) || !sameValue(out[1]!, libm.sin(x))) {
          expect.fail(`sincosInto(${x}) = ${out[0]}, ${out[1]}; cos, sin = ${libm.cos(x)}, ${libm.sin(x)}`);
        }
      }
    }
    for (const x of [0, -0, Math.PI / 4, -Math.PI / 4, Math.PI, 1e300, -1e300, Infinity, -Infinity, NaN]) {
      libm.sincosInto(x, out, 0);
      expect(sameValue(out[0]!, libm.cos(x)) && sameValue(out[1]!, libm.sin(x)), `x = ${x}`).toBe(true);
    }
  });
});
