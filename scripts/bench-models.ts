// Real-time factor of models simulated body for body (src/sim/modelSimulation.ts), headless: for each model of
// tests/fixtures/opensim/models/ and each case of tests/fixtures/opensim/forward_models.json (its locks and
// excitations), S simulated seconds timed after an untimed warm-up, as wall-clock and CPU real-time factors,
// with the worst last-0.5 s error against OpenSim of the 2 s fixture run (deg, mm). Prints, never asserts.
// Run: npx tsx scripts/bench-models.ts [--seconds S] [--substeps N,...]
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { parseAnyModel } from '../src/model/load.ts';
import type { AnyModel } from '../src/model/schema.ts';
import { MODEL_SOLVER_ITERATIONS, ModelSimulation } from '../src/sim/modelSimulation.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../tests/fixtures/opensim/forward_models.json'), 'utf8')) as {
  cases: {
    name: string;
    model: string;
    locked: string[];
    excitations: Record<string, number>;
    translational: string[];
    last_half_second_mean: Record<string, number>;
  }[];
};
const args = process.argv.slice(2);
const flag = (name: string, fallback: string) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1]! : fallback;
};
const seconds = Number(flag('seconds', '4'));
const substeps = flag('substeps', String(MODEL_SOLVER_ITERATIONS)).split(',').map(Number);
const DEG = 180 / Math.PI;
const print = (line: string) => process.stdout.write(`${line}\n`);

function load(file: string): AnyModel | string {
  try {
    const m = parseAnyModel(
      JSON.parse(
        readFileSync(here(`../tests/fixtures/opensim/models/${file.replace(/\.osim$/, '.json')}`), 'utf8'),
      ),
    );
    return m;
  } catch (e) {
    return e instanceof Error ? e.message.split('\n')[0]! : String(e);
  }
}

print(
  `load average ${loadavg()
    .map((x) => x.toFixed(2))
    .join(' ')} (2 cores)`,
);
for (const c of fixture.cases) {
  const model = load(c.model);
  if (typeof model === 'string') {
    print(`${c.name}: skipped (${model})`);
    continue;
  }
  for (const n of substeps) {
    let made: ModelSimulation;
    try {
      made = await ModelSimulation.create(model, {
        hold: c.locked,
        excitations: c.excitations,
        solverIterations: n,
      });
    } catch (e) {
      print(`${c.name}: skipped (${e instanceof Error ? e.message : String(e)})`);
      break;
    }
    const sim = made;
    const names = sim.coordinateNames;
    const held = new Set([...c.locked, ...model.coordinates.filter((x) => x.locked).map((x) => x.name)]);
    const sums = new Float64Array(names.length);
    let count = 0;
    const q = new Float64Array(names.length);
    // The fixture's 2 s first (its error), untimed but for the CPU, then the timed seconds.
    for (let s = 1; s <= Math.round(2 / sim.dt); s++) {
      sim.step(1);
      if (sim.time >= 1.5 - 1e-9 && s % 5 === 0) {
        sim.coordinates(q);
        for (let i = 0; i < q.length; i++) sums[i] = sums[i]! + q[i]!;
        count++;
      }
    }
    let deg = 0;
    let mm = 0;
    names.forEach((name, i) => {
      if (held.has(name)) return;
      const e = Math.abs(sums[i]! / count - c.last_half_second_mean[name]!);
      if (c.translational.includes(name)) mm = Math.max(mm, e * 1000);
      else deg = Math.max(deg, e * DEG);
    });
    const steps = Math.round(seconds / sim.dt);
    const c0 = process.cpuUsage();
    const t0 = performance.now();
    sim.step(steps);
    const wall = (performance.now() - t0) / 1000;
    const cpu = process.cpuUsage(c0);
    const cpuSeconds = (cpu.user + cpu.system) / 1e6;
    print(
      `${c.name} (${model.bodies.length} bodies, ${sim.description.joints.length} joints, ${model.muscles.length} muscles), ` +
        `${n} substeps: rtf ${(seconds / wall).toFixed(2)} wall, ${(seconds / cpuSeconds).toFixed(2)} cpu; ` +
        `${((cpuSeconds / steps) * 1e6).toFixed(0)} us/step cpu; worst last-0.5 s error ${deg.toFixed(2)} deg, ${mm.toFixed(2)} mm`,
    );
    sim.free();
  }
}
