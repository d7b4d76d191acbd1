// Measures what the physics step, the fiber interval and the PGS iterations trade: agreement with OpenSim
// (worst last-0.5 s error over the six reference patterns, deg), steadiness (the fastest body in the last
// 0.2 s of 2 s with every muscle at 1.0, pelvis fixed: a settled body should be still), the worst joint
// separation in a free fall with every muscle at 1.0, and CPU time per simulated second.
// Run: npx tsx scripts/bench-timestep.ts [dt_ms,...] [fiber_intervals,...] [[substeps x]pgs,...]
// e.g. `npx tsx scripts/bench-timestep.ts 2,3 2,4 1x8,2x4` (a benchmark for choosing defaults, not a test;
// defaults 1,2,3,4 ms, intervals 1,2,4, PGS 4,8 with the default substeps)
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseModel } from '../src/model/load.ts';
import { OPENSIM_RULES } from '../src/model/muscle/rules.ts';
import { Simulation, type SimulationOptions } from '../src/sim/simulation.ts';

const model = parseModel(
  JSON.parse(readFileSync(fileURLToPath(new URL('../public/muscles.json', import.meta.url)), 'utf8')),
);
const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../tests/fixtures/opensim/forward.json', import.meta.url)), 'utf8'),
) as {
  patterns: {
    name: string;
    excitations: Record<string, number>;
    last_half_second_mean: Record<string, number>;
  }[];
};
const COMPARED = ['hip_flexion', 'knee_angle', 'ankle_angle'].flatMap((c) => [`${c}_r`, `${c}_l`]);
const DEG = 180 / Math.PI;

let cpuSeconds = 0;
let simSeconds = 0;
async function run(options: SimulationOptions, seconds: number, each: (sim: Simulation, t: number) => void) {
  const sim = await Simulation.create(model, options);
  const steps = Math.round(seconds / sim.dt);
  const c0 = process.cpuUsage();
  for (let s = 1; s <= steps; s++) {
    sim.step(1);
    each(sim, s * sim.dt);
  }
  const c = process.cpuUsage(c0);
  cpuSeconds += (c.user + c.system) / 1e6;
  simSeconds += seconds;
  sim.free();
}

async function measure(base: SimulationOptions): Promise<string> {
  cpuSeconds = 0;
  simSeconds = 0;
  let worst = 0;
  const byPattern: string[] = [];
  for (const p of fixture.patterns) {
    let patternWorst = 0;
    const sums = new Float64Array(COMPARED.length);
    let n = 0;
    await run(
      { ...base, preset: 'opensim', lockLumbar: true, rules: OPENSIM_RULES, excitations: p.excitations },
      2,
      (sim, t) => {
        if (t <= 1.5 + 1e-9) return;
        const q = sim.coordinates();
        COMPARED.forEach((c, i) => {
          sums[i]! += q[sim.coordinateNames.indexOf(c)]!;
        });
        n++;
      },
    );
    COMPARED.forEach((c, i) => {
      const range = model.coordinates.find((x) => x.name === c)!.range;
      const ref = Math.min(range[1], Math.max(range[0], p.last_half_second_mean[c]!));
      patternWorst = Math.max(patternWorst, Math.abs(sums[i]! / n - ref) * DEG);
    });
    worst = Math.max(worst, patternWorst);
    byPattern.push(`${p.name}:${patternWorst.toFixed(2)}`);
  }
  const all = Object.fromEntries(model.muscles.map((m) => [m.name, 1]));
  let jitter = 0;
  await run({ ...base, excitations: all }, 2, (sim, t) => {
    if (t < 1.8) return;
    const v = sim.bodyVelocities();
    for (let b = 0; b < sim.bodyNames.length; b++)
      jitter = Math.max(jitter, Math.hypot(v[6 * b]!, v[6 * b + 1]!, v[6 * b + 2]!));
  });
  let separation = 0;
  await run({ ...base, pelvis: 'free', excitations: all }, 2, (sim) => {
    for (const d of sim.jointSeparations()) separation = Math.max(separation, d);
  });
  return [
    `opensim_worst_deg=${worst.toFixed(2)}`,
    `still_max_speed=${jitter.toFixed(3)}`,
    `free_max_separation_mm=${(separation * 1000).toFixed(2)}`,
    `cpu_us_per_sim_ms=${((cpuSeconds / simSeconds) * 1e3).toFixed(1)}`,
    `by_pattern_deg=${byPattern.join(',')}`,
  ].join(' ');
}

const list = (arg: string | undefined, fallback: string) => (arg ?? fallback).split(',');
const dts = list(process.argv[2], '1,2,3,4').map((x) => Number(x) / 1000);
const intervals = list(process.argv[3], '1,2,4').map(Number);
// "4" (PGS iterations, default substeps) or "2x4" (substeps x PGS iterations).
const solvers = list(process.argv[4], '4,8').map((s) => {
  const [a, b] = s.split('x');
  return b === undefined
    ? { pgsIterations: Number(a) }
    : { solverIterations: Number(a), pgsIterations: Number(b) };
});
for (const dt of dts) {
  for (const fiberInterval of intervals) {
    for (const solver of solvers) {
      const line = await measure({ dt, fiberInterval, ...solver });
      const substeps = solver.solverIterations === undefined ? '' : `${solver.solverIterations}x`;
      process.stdout.write(
        `dt=${dt * 1000}ms fiber_interval=${fiberInterval} pgs=${substeps}${solver.pgsIterations} ${line}\n`,
      );
    }
  }
}
