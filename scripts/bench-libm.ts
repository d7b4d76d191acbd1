// ns per call of the deterministic libm (src/model/math/libm.ts) against the engine's Math.*, on inputs in
// the ranges the physics uses. Each variant gets its own loop (compiled separately, so every call site stays
// monomorphic); variants alternate over several rounds and the median per call is printed.
// With --chromium it also loads the same libm (built by Vite) into Debian's headless Chromium and
//   - prints how many of 100k outputs per function match Node's bits, for libm and for Math.*,
//   - repeats the timing there (wall clock via performance.now, main thread).
// Run: npx tsx scripts/bench-libm.ts [--rounds 7] [--chromium]   (prints; asserts nothing)
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { chromium } from '@playwright/test';
import { build, type Rollup } from 'vite';
import { chromiumLaunchOptions } from '../e2e/chromium.ts';
import * as libm from '../src/model/math/libm.ts';

const args = process.argv.slice(2);
const roundsAt = args.indexOf('--rounds');
const ROUNDS = roundsAt >= 0 ? Number(args[roundsAt + 1]) : 7;
const SIZE = 4096;
const CALLS = 2_000_000;

const print = (line: string) => process.stdout.write(`${line}\n`);
const load = () =>
  loadavg()
    .map((l) => l.toFixed(2))
    .join(' ');

// xorshift32: reproducible inputs, not a physics random source.
function generator(seed: number): () => number {
  let s = seed;
  return () => {
    s ^= s << 13;
    s ^= s >>> 17;
    s ^= s << 5;
    return (s >>> 0) / 4294967296;
  };
}

type Name = 'sin' | 'cos' | 'exp' | 'log' | 'atan2' | 'asin' | 'acos' | 'hypot2' | 'hypot3' | 'hypot4';
// [name, arity, Math counterpart, low, high of the physics-range inputs]
const CASES: [Name, number, string, number, number][] = [
  ['sin', 1, 'sin', -2 * Math.PI, 2 * Math.PI],
  ['cos', 1, 'cos', -2 * Math.PI, 2 * Math.PI],
  ['exp', 1, 'exp', -20, 5],
  ['log', 1, 'log', 1e-3, 10],
  ['atan2', 2, 'atan2', -1, 1],
  ['asin', 1, 'asin', -1, 1],
  ['acos', 1, 'acos', -1, 1],
  ['hypot2', 2, 'hypot', -1, 1],
  ['hypot3', 3, 'hypot', -1, 1],
  ['hypot4', 4, 'hypot', -1, 1],
];

interface TimingArg {
  cases: [string, number, string, number, number][];
  rounds: number;
  size: number;
  calls: number;
}

/**
 * Times every case; self-contained (runs in Node and, serialised, in the page). `lib` holds the libm
 * functions, `now` a clock in ms. Returns [libm ns/call, Math ns/call] per case.
 */
function timeAll(
  arg: TimingArg,
  lib: Record<string, (...x: number[]) => number>,
  now: () => number,
): number[][] {
  let s = 12345;
  const unit = () => {
    s ^= s << 13;
    s ^= s >>> 17;
    s ^= s << 5;
    return (s >>> 0) / 4294967296;
  };
  const out: number[][] = [];
  let sink = 0;
  for (const [name, arity, mathName, lo, hi] of arg.cases) {
    const a = Float64Array.from({ length: arg.size }, () => lo + (hi - lo) * unit());
    const b = Float64Array.from({ length: arg.size }, () => lo + (hi - lo) * unit());
    const call = ['a[i]', 'b[i]', 'a[j]', 'b[j]'].slice(0, arity).join(', ');
    const mask = arg.size - 1;
    const body = `let s = 0; for (let k = 0; k < ${arg.calls}; k++) { const i = k & ${mask}; const j = (k + 7) & ${mask}; s += f(${call}); } return s;`;
    // A fresh Function per variant, with its own source text: V8 caches compiled sources, and two loops of
    // the same text would share call feedback (one polymorphic call site instead of two monomorphic ones).
    const loop = (f: unknown, tag: string) =>
      (
        new Function('f', `return function (a, b) { /* ${name} ${tag} */ ${body} };`) as (
          g: unknown,
        ) => (a: Float64Array, b: Float64Array) => number
      )(f);
    const mine = loop(lib[name], 'libm');
    const ref = loop((Math as unknown as Record<string, unknown>)[mathName], 'Math');
    for (let w = 0; w < 3; w++) sink += mine(a, b) + ref(a, b); // warm-up: both optimised before timing
    const tm: number[] = [];
    const tr: number[] = [];
    for (let r = 0; r < arg.rounds; r++) {
      let t = now();
      sink += mine(a, b);
      tm.push(((now() - t) * 1e6) / arg.calls);
      t = now();
      sink += ref(a, b);
      tr.push(((now() - t) * 1e6) / arg.calls);
    }
    const median = (xs: number[]) => [...xs].sort((p, q) => p - q)[xs.length >> 1]!;
    out.push([median(tm), median(tr)]);
  }
  if (sink === 42) out.push([]); // keep the sums alive
  return out;
}

function printTiming(t: number[][]): void {
  print('function   libm ns/call   Math ns/call   ratio');
  CASES.forEach(([name], k) => {
    const [m, q] = t[k]!;
    print(
      `${name.padEnd(10)} ${m!.toFixed(1).padStart(12)} ${q!.toFixed(1).padStart(14)} ${(m! / q!).toFixed(2).padStart(7)}`,
    );
  });
}

const cpuMs = () => {
  const u = process.cpuUsage();
  return (u.user + u.system) / 1000;
};

print(
  `Node ${process.versions.node}, V8 ${process.versions.v8}: ${ROUNDS} rounds x ${CALLS} calls, CPU time`,
);
print(`load average before: ${load()}`);
printTiming(timeAll({ cases: CASES, rounds: ROUNDS, size: SIZE, calls: CALLS }, libm as never, cpuMs));
print(`load average after: ${load()}`);

if (args.includes('--chromium')) await chromiumRun();

async function chromiumRun(): Promise<void> {
  const built = (await build({
    configFile: false,
    logLevel: 'silent',
    build: {
      write: false,
      minify: false,
      lib: {
        entry: fileURLToPath(new URL('../src/model/math/libm.ts', import.meta.url)),
        formats: ['iife'],
        name: 'libm',
      },
    },
  })) as Rollup.RollupOutput[];
  const code = built[0]!.output[0].code;

  // Inputs: the physics ranges above plus wide ones, 100k per function, as raw bytes.
  const N = 100_000;
  const rnd = generator(987654321);
  const f64 = new Float64Array(1);
  const u32 = new Uint32Array(f64.buffer);
  const anyFinite = () => {
    for (;;) {
      u32[0] = (rnd() * 4294967296) >>> 0;
      u32[1] = (rnd() * 4294967296) >>> 0;
      if (Number.isFinite(f64[0]!)) return f64[0]!;
    }
  };
  const inputs = CASES.map(([, arity, , lo, hi]) =>
    Float64Array.from({ length: N * arity }, (_, i) => {
      const kind = Math.floor(i / arity) % 4; // 3 in 4 physics range, 1 in 4 any finite bits
      return kind < 3 ? lo + (hi - lo) * rnd() : anyFinite();
    }),
  );
  const evalAll = (lib: Record<string, (...x: number[]) => number>) =>
    CASES.map(([name, arity, mathName], k) => {
      const xs = inputs[k]!;
      const mine = new Float64Array(N);
      const ref = new Float64Array(N);
      const mf = lib[name]!;
      const rf = (Math as unknown as Record<string, (...x: number[]) => number>)[mathName]!;
      for (let i = 0; i < N; i++) {
        const a = xs.subarray(i * arity, (i + 1) * arity);
        mine[i] = mf(...a);
        ref[i] = rf(...a);
      }
      return [mine, ref];
    });
  const nodeOut = evalAll(libm as never);

  const browser = await chromium.launch(chromiumLaunchOptions);
  try {
    const page = await browser.newPage();
    await page.setContent('<!doctype html><title>libm</title>');
    // tsx's transform names functions through a __name helper; the page needs it for serialised callbacks.
    await page.addScriptTag({ content: `globalThis.__name = (f) => f;\n${code}` });
    const toB64 = (a: Float64Array) => Buffer.from(a.buffer, a.byteOffset, a.byteLength).toString('base64');
    const fromB64 = (s: string) => {
      const b = Buffer.from(s, 'base64');
      return new Float64Array(b.buffer, b.byteOffset, b.byteLength / 8);
    };
    const pageOut = await page.evaluate(
      ({ cases, n, data }) => {
        const lib = (globalThis as unknown as { libm: Record<string, (...x: number[]) => number> }).libm;
        const dec = (s: string) => new Float64Array(Uint8Array.from(atob(s), (c) => c.charCodeAt(0)).buffer);
        const enc = (a: Float64Array) => {
          const bytes = new Uint8Array(a.buffer);
          let bin = '';
          for (let i = 0; i < bytes.length; i++) bin += String.fromCharCode(bytes[i]!);
          return btoa(bin);
        };
        return cases.map(([name, arity, mathName], k) => {
          const xs = dec(data[k]!);
          const mine = new Float64Array(n);
          const ref = new Float64Array(n);
          const mf = lib[name]!;
          const rf = (Math as unknown as Record<string, (...x: number[]) => number>)[mathName]!;
          for (let i = 0; i < n; i++) {
            const a = xs.subarray(i * arity, (i + 1) * arity);
            mine[i] = mf(...a);
            ref[i] = rf(...a);
          }
          return [enc(mine), enc(ref)];
        });
      },
      { cases: CASES, n: N, data: inputs.map(toB64) },
    );
    const version = await page.evaluate(() => navigator.userAgent.match(/Chrome\/[\d.]+/)?.[0] ?? '?');
    const sameBits = (a: Float64Array, b: Float64Array) => {
      const x = new Uint32Array(a.buffer, a.byteOffset, a.length * 2);
      const y = new Uint32Array(b.buffer, b.byteOffset, b.length * 2);
      let same = 0;
      for (let i = 0; i < a.length; i++) {
        const nan = Number.isNaN(a[i]!) && Number.isNaN(b[i]!); // NaN payloads are not observable physics
        if (nan || (x[2 * i] === y[2 * i] && x[2 * i + 1] === y[2 * i + 1])) same++;
      }
      return same;
    };
    print(
      `\n${version} vs Node, ${N} inputs per function (3/4 physics range, 1/4 any finite bits): bit-identical outputs`,
    );
    print('function   libm (Chromium = Node)   Math.* (Chromium = Node)');
    CASES.forEach(([name], k) => {
      const [pm, pr] = pageOut[k]!;
      const [nm, nr] = nodeOut[k]!;
      print(
        `${name.padEnd(10)} ${String(sameBits(fromB64(pm!), nm!)).padStart(22)} ${String(sameBits(fromB64(pr!), nr!)).padStart(26)}`,
      );
    });

    print(`\n${version}: ${ROUNDS} rounds x ${CALLS} calls, wall clock (performance.now), page main thread`);
    print(`load average before: ${load()}`);
    const t = await page.evaluate(
      ({ arg, src }) => {
        const lib = (globalThis as unknown as { libm: Record<string, (...x: number[]) => number> }).libm;
        const f = new Function(`return ${src}`)() as typeof timeAll;
        return f(arg, lib, () => performance.now());
      },
      { arg: { cases: CASES, rounds: ROUNDS, size: SIZE, calls: CALLS }, src: timeAll.toString() },
    );
    printTiming(t);
    print(`load average after: ${load()}`);
  } finally {
    await browser.close();
  }
}
