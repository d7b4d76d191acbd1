// ns per muscle evaluation and per 8 ms step for the three muscle models behind src/model/muscle/model.ts, all 92
// gait2392 muscles, states near equilibrium with the MTU moving. Prints, never asserts. Interleaved blocks, best of 7.
// Usage: npx tsx scripts/bench-muscle-models.ts
import { readFileSync } from 'node:fs';
import { parseModel } from '../src/model/load.ts';
import { replaceMusclesWithDeGroote } from '../src/model/muscle/degroote/convert.ts';
import { createMuscleModel, createMuscleModelOutput, type MuscleModel } from '../src/model/muscle/model.ts';
import type { AnyMuscle, MillardMuscle } from '../src/model/schema.ts';
import { millardMuscleOf } from '../tests/opensim/millardFixture.ts';

const thelen = parseModel(JSON.parse(readFileSync('public/muscles.json', 'utf8')));
const sets: [string, AnyMuscle[]][] = [
  ['Thelen2003Muscle', thelen.muscles],
  ['Millard2012EquilibriumMuscle', thelen.muscles.map((m): MillardMuscle => millardMuscleOf(m.name))],
  ['DeGrooteFregly2016Muscle', replaceMusclesWithDeGroote(thelen).muscles],
];
const out = createMuscleModelOutput();
const N = 200;

function bench(models: MuscleModel[], mtu: Float64Array) {
  const states = models.map((m, i) => m.createState(0.3, mtu[i]!));
  let t0 = process.hrtime.bigint();
  let sink = 0;
  for (let k = 0; k < N; k++) {
    for (let i = 0; i < models.length; i++) {
      const s = states[i]!;
      sink += models[i]!.evaluate(0.3, s.fiber * (1 + 1e-4 * (k % 3)), mtu[i]!, 0, out).tendonForce;
    }
  }
  const evalNs = Number(process.hrtime.bigint() - t0) / (N * models.length);
  t0 = process.hrtime.bigint();
  for (let k = 0; k < N; k++) {
    const u = 0.3 + 0.2 * Math.sin(k * 0.05);
    for (let i = 0; i < models.length; i++) {
      // The MTU moves 1 mm per step back and forth (about 0.12 m/s), excitation changes.
      const m = mtu[i]! * (1 + 0.01 * Math.sin(k * 0.1));
      models[i]!.step(states[i]!, u, m, 0.008, out);
      sink += out.tendonForce;
    }
  }
  const stepNs = Number(process.hrtime.bigint() - t0) / (N * models.length);
  if (!Number.isFinite(sink)) throw new Error('non-finite force');
  return { evalNs, stepNs };
}

const built = sets.map(([name, muscles]) => {
  const models = muscles.map(createMuscleModel);
  const mtu = Float64Array.from(muscles, (m) => m.optimalFiberLength + 1.02 * m.tendonSlackLength);
  return { name, models, mtu, best: { evalNs: Infinity, stepNs: Infinity } };
});
for (let round = 0; round < 7; round++) {
  for (const b of built) {
    const r = bench(b.models, b.mtu);
    b.best.evalNs = Math.min(b.best.evalNs, r.evalNs);
    b.best.stepNs = Math.min(b.best.stepNs, r.stepNs);
  }
}
const load = readFileSync('/proc/loadavg', 'utf8').split(' ')[0];
process.stdout.write(`load average ${load}; best of 7 blocks of ${N} x 92 muscles\n`);
for (const b of built) {
  const per92 = (b.best.stepNs * 92) / 1000;
  process.stdout.write(
    `${b.name.padEnd(30)} evaluate ${b.best.evalNs.toFixed(0).padStart(6)} ns  step ${b.best.stepNs
      .toFixed(0)
      .padStart(6)} ns  (92 muscles: ${per92.toFixed(1)} us per 8 ms fiber step)\n`,
  );
}
