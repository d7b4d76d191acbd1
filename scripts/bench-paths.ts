// Times compilePaths(...).update and updateLengths (the physics step's) for every muscle of public/muscles.json,
// and counts the garbage collections during the physics step's calls: the passes are written to allocate
// nothing (their placement and segment results live in registers once V8 inlines them, see
// src/model/path/segment.ts), so any collection there means a call V8 no longer inlines.
// Run: npx tsx scripts/bench-paths.ts   (prints microseconds per update; not a test)
import { readFileSync } from 'node:fs';
import { PerformanceObserver } from 'node:perf_hooks';
import { fileURLToPath } from 'node:url';
import { forwardKinematics } from '../src/model/kinematics/forward.ts';
import { packBodyPoses, packCoordinates } from '../src/model/kinematics/packed.ts';
import { parseModel } from '../src/model/load.ts';
import { compilePaths } from '../src/model/path/compiled.ts';

const model = parseModel(
  JSON.parse(readFileSync(fileURLToPath(new URL('../public/muscles.json', import.meta.url)), 'utf8')),
);
const bodies = model.bodies.map((b) => b.name);
const coordinates = model.coordinates.map((c) => c.name);
const paths = compilePaths(model, bodies, coordinates);

// A handful of poses across the ranges (deterministic), cycled so the conditional points switch.
const poses = [0, 1, 2, 3].map((k) => {
  const q = Object.fromEntries(
    model.coordinates.map((c, i) => [
      c.name,
      c.range[0] + ((c.range[1] - c.range[0]) * ((i * 7 + k * 3) % 10)) / 9,
    ]),
  );
  return {
    bodyPoses: packBodyPoses(forwardKinematics(model, q), bodies),
    q: packCoordinates(model, q, coordinates),
  };
});
const velocities = new Float64Array(6 * bodies.length).map((_, i) => Math.sin(i));
const qdot = new Float64Array(coordinates.length).fill(1);
const tensions = new Float64Array(model.muscles.length).fill(100);
const wrenches = new Float64Array(6 * bodies.length);
const generalized = new Float64Array(coordinates.length);

// The machine may be shared, so report the best and the median of several batches.
function time(label: string, run: (i: number) => void): void {
  for (let i = 0; i < 20_000; i++) run(i); // warm up
  const batches: number[] = [];
  const n = 40_000;
  for (let b = 0; b < 9; b++) {
    const t0 = performance.now();
    for (let i = 0; i < n; i++) run(i);
    batches.push(((performance.now() - t0) * 1000) / n);
  }
  batches.sort((a, b) => a - b);
  process.stdout.write(`${label}: best ${batches[0]!.toFixed(2)} us, median ${batches[4]!.toFixed(2)} us\n`);
}

process.stdout.write(`${model.muscles.length} muscles, ${paths.points.length / 3} path point slots\n`);
time(`update (${model.muscles.length} muscles)`, (i) => {
  const p = poses[i & 3]!;
  paths.update(p.bodyPoses, p.q);
});
time(`updateLengths (the physics step's)`, (i) => {
  const p = poses[i & 3]!;
  paths.updateLengths(p.bodyPoses, p.q);
});
time('accumulateGeneralizedForces', () => paths.accumulateGeneralizedForces(tensions, generalized));
paths.update(poses[0]!.bodyPoses, poses[0]!.q);
time('updateSpeeds', () => paths.updateSpeeds(velocities, qdot));
time('accumulateWrenches', () => paths.accumulateWrenches(tensions, wrenches));

// A collection per few MB allocated: 300,000 steps that allocated even 16 bytes each would show dozens.
const steps = 300_000;
let collections = 0;
const observer = new PerformanceObserver((list) => {
  collections += list.getEntries().length;
});
observer.observe({ entryTypes: ['gc'] });
await new Promise((resolve) => setTimeout(resolve, 50));
collections = 0;
for (let i = 0; i < steps; i++) {
  const p = poses[i & 3]!;
  paths.updateLengths(p.bodyPoses, p.q);
  paths.accumulateWrenches(tensions, wrenches);
  paths.accumulateGeneralizedForces(tensions, generalized);
}
// The observer reports asynchronously.
await new Promise((resolve) => setTimeout(resolve, 50));
observer.disconnect();
process.stdout.write(`garbage collections during ${steps} physics-step calls: ${collections}\n`);
