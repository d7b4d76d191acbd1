// Times the pose controller's tick in Node: a 3 s reach (right knee to 60 deg flexion, left hip to 30 deg) per
// preset, ticking every DEFAULT_CONTROL_INTERVAL physics steps as the app and the CLI do, after a 1 s warm-up
// reach (V8 compiles the hot code in the first ~0.1 s of ticks, which then take tens of ms). Each variant runs
// ROUNDS times in this one process (A/B under the same load).
//
// Per tick it records the wall time, the process CPU time (process.cpuUsage: user + system of every thread,
// so a garbage collection on a helper thread counts too), the optimiser's active-set iterations, and whether a
// garbage collection (PerformanceObserver 'gc') overlapped it. It prints median, p95, p99 and max of each, the
// ticks whose wall time is far above their CPU time (the thread was not running: machine load), the slow ticks'
// iterations and GC overlaps, the heap bytes one tick allocates (heapUsed over a burst of ticks with no GC in
// between), the statics' share and the physics step for scale, with the load average.
// Run: npx tsx scripts/bench-control.ts   (a benchmark, not a test: numbers depend on the machine's load)
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { PerformanceObserver } from 'node:perf_hooks';
import { fileURLToPath } from 'node:url';
import { DEFAULT_TICK_ITERATIONS, PoseController } from '../src/control/poseController.ts';
import { parseModel } from '../src/model/load.ts';
import { PRESETS } from '../src/model/preset.ts';
import { Simulation } from '../src/sim/simulation.ts';

const model = parseModel(
  JSON.parse(readFileSync(fileURLToPath(new URL('../public/muscles.json', import.meta.url)), 'utf8')),
);
const DEG = Math.PI / 180;
const SECONDS = 3;
const ROUNDS = Number(process.env.ROUNDS ?? 2);
/** A tick counts as descheduled when its wall time exceeds its CPU time by this much (ms). */
const PREEMPTED_MS = 0.5;
/** Ticks slower than this (ms, CPU time) are listed by cause. */
const SLOW_MS = 1;

const gcs: { start: number; end: number }[] = [];
new PerformanceObserver((list) => {
  for (const e of list.getEntries()) gcs.push({ start: e.startTime, end: e.startTime + e.duration });
}).observe({ entryTypes: ['gc'] });

function quantile(sorted: readonly number[], q: number): number {
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))]!;
}

function stats(values: readonly number[]): string {
  const s = [...values].sort((a, b) => a - b);
  const f = (x: number) => x.toFixed(3);
  return `median ${f(quantile(s, 0.5))}, p95 ${f(quantile(s, 0.95))}, p99 ${f(quantile(s, 0.99))}, max ${f(s.at(-1)!)} ms`;
}

async function warmUp(preset: (typeof PRESETS)[number]): Promise<void> {
  const sim = await Simulation.create(model, { preset, pelvis: 'fixed' });
  const controller = new PoseController(model, sim);
  controller.setTargets({ knee_angle_l: -45 * DEG, hip_flexion_r: 20 * DEG });
  controller.step(Math.round(1 / sim.dt));
  sim.free();
}

/** Heap bytes allocated per tick: heapUsed over bursts of ticks at one state, keeping bursts no GC cut. */
function bytesPerTick(controller: PoseController): number | null {
  const BURST = 200;
  for (let attempt = 0; attempt < 10; attempt++) {
    const before = gcs.length;
    const h0 = process.memoryUsage().heapUsed;
    for (let i = 0; i < BURST; i++) controller.tick();
    const h1 = process.memoryUsage().heapUsed;
    if (gcs.length === before && h1 >= h0) return (h1 - h0) / BURST;
  }
  return null;
}

/** A/B: the tick's iteration bound (the default) against solving every tick to convergence. */
const VARIANTS = [
  { name: `bounded (${DEFAULT_TICK_ITERATIONS} iterations a tick)`, tickIterations: DEFAULT_TICK_ITERATIONS },
  { name: 'unbounded', tickIterations: Number.POSITIVE_INFINITY },
] as const;

for (let round = 1; round <= ROUNDS; round++) {
  for (const preset of PRESETS) {
    await warmUp(preset);
    for (const variant of VARIANTS) {
      const sim = await Simulation.create(model, { preset, pelvis: 'fixed' });
      const controller = new PoseController(model, sim, { tickIterations: variant.tickIterations });
      controller.setTargets({ knee_angle_r: -60 * DEG, hip_flexion_l: 30 * DEG });
      const wall: number[] = [];
      const cpu: number[] = [];
      const iterations: number[] = [];
      const windows: number[] = [];
      let unconverged = 0;
      const statics: number[] = [];
      const steps: number[] = [];
      const total = Math.round(SECONDS / sim.dt);
      for (let s = 0; s < total; s++) {
        if (s % controller.interval === 0) {
          const c0 = process.cpuUsage();
          const t0 = performance.now();
          controller.tick();
          const t1 = performance.now();
          const c1 = process.cpuUsage(c0);
          wall.push(t1 - t0);
          cpu.push((c1.user + c1.system) / 1000);
          iterations.push(controller.lastTick!.optimisation.iterations);
          if (!controller.lastTick!.optimisation.converged) unconverged++;
          windows.push(t0, t1);
          // The statics alone, at the same state (the tick reads them first).
          const t2 = performance.now();
          controller.statics.update();
          statics.push(performance.now() - t2);
        }
        const t3 = performance.now();
        sim.step(1);
        steps.push(performance.now() - t3);
      }
      // The observer's entries arrive on the event loop, which the synchronous run above never reached.
      await new Promise((resolve) => setTimeout(resolve, 10));
      const gcHit = wall.map((_, k) =>
        gcs.some((g) => g.end >= windows[2 * k]! && g.start <= windows[2 * k + 1]!),
      );
      const gcInRun = gcs.filter((g) => g.end >= windows[0]! && g.start <= windows.at(-1)!);
      const warm = <T>(xs: readonly T[]) => xs.slice(1);
      const w = warm(wall);
      const c = warm(cpu);
      const it = warm(iterations);
      const g = warm(gcHit);
      const preempted = w.filter((x, i) => x - c[i]! > PREEMPTED_MS).length;
      const slow = c.flatMap((x, i) => (x > SLOW_MS ? [i] : []));
      const slowGc = slow.filter((i) => g[i]).length;
      const slowIt = slow.map((i) => it[i]!);
      const itSorted = [...it].sort((a, b) => a - b);
      const reached = controller.statics;
      reached.update();
      const goal = controller.targets;
      const worstError =
        Math.max(...controller.coordinates.map((c, k) => Math.abs(reached.q[k]! - goal[c]!))) / DEG;
      const bytes = bytesPerTick(controller);
      process.stdout.write(
        [
          `${preset}, ${variant.name}, round ${round}: ${wall.length} ticks over ${SECONDS} s (every ${controller.interval} steps of ${sim.dt} s), load_avg_1m=${loadavg()[0]!.toFixed(2)}`,
          `  tick wall: ${stats(w)}; first (cold optimiser) ${wall[0]!.toFixed(3)} ms`,
          `  tick CPU:  ${stats(c)}`,
          `  wall - CPU > ${PREEMPTED_MS} ms (descheduled): ${preempted} ticks; ticks overlapping a GC: ${g.filter(Boolean).length} (GCs in the run: ${gcInRun.length}, longest ${Math.max(0, ...gcInRun.map((x) => x.end - x.start)).toFixed(3)} ms)`,
          `  CPU > ${SLOW_MS} ms: ${slow.length} ticks, ${slowGc} of them with a GC, their iterations ${slowIt.join(',') || '-'}`,
          `  optimiser iterations: mean ${(it.reduce((a, b) => a + b, 0) / it.length).toFixed(2)}, p99 ${quantile(itSorted, 0.99)}, max ${itSorted.at(-1)}, ticks stopped by the bound ${unconverged}`,
          `  reach: worst |q - target| at the end ${worstError.toFixed(3)} deg`,
          `  heap allocated per tick: ${bytes === null ? 'unmeasured (GC in every burst)' : `${bytes.toFixed(0)} B`}`,
          `  statics (body state, gravity, inertias, moment arms): ${stats(warm(statics))}`,
          `  physics step for scale: ${stats(steps)}`,
          '',
        ].join('\n'),
      );
      sim.free();
    }
  }
}
