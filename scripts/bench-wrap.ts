// Microseconds per wrapped-path update (WrappedPath.compute + forces) for each path of the OpenSim wrap fixture
// (tests/fixtures/opensim/wrap.json): the small models' single wraps by kind, arm26's six muscles, Rajagopal's wrapped right-leg muscles and the shoulder model's, cycling
// through the fixture's poses: wall-clock and this process's CPU time (the CPU figure holds up better on a loaded
// machine). With --run MODEL.json: a model's wrapped paths over a run of its simulation (src/sim/modelSimulation.ts,
// root held, every muscle at 0.2, 200 steps recorded after 100), the recorded inputs replayed on fresh paths cold
// (OpenSim's refinement) and warm (WrappedPathOptions.warmStart), alternately: microseconds of CPU a step, and how
// far the warm start's lengths and unit forces lie from the cold start's. Prints, never asserts.
// Usage: npx tsx scripts/bench-wrap.ts [--rounds N] [--run MODEL.json]
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { parseAnyModel } from '../src/model/load.ts';
import { WrappedPath } from '../src/model/path/wrap/wrappedPath.ts';
import { jointCoordinateNames } from '../src/model/schema.ts';
import { ModelSimulation } from '../src/sim/modelSimulation.ts';
import { FixturePath, loadWrapFixture } from '../tests/opensim/wrapFixture.ts';

const rounds = Number(process.argv[process.argv.indexOf('--rounds') + 1]) || 5;
const run = process.argv.includes('--run') ? process.argv[process.argv.indexOf('--run') + 1]! : null;
if (run !== null) {
  await benchRun(run);
  process.exit(0);
}

/** One recorded WrappedPath.compute: which path (first-call order) and its inputs. */
interface Call {
  path: number;
  points: Float64Array;
  active: boolean[] | null;
  poses: Float64Array;
}

async function benchRun(file: string): Promise<void> {
  const model = parseAnyModel(JSON.parse(readFileSync(file, 'utf8')));
  const root = model.joints.find((j) => !model.joints.some((k) => k.child === j.parent));
  const rootCoordinates = root ? jointCoordinateNames(root) : [];
  const hold = rootCoordinates.length === 6 ? rootCoordinates : [];
  const original = WrappedPath.prototype.compute;
  let recording: Call[] | null = null;
  let order: WrappedPath[] = [];
  WrappedPath.prototype.compute = function (this: WrappedPath, points, active, poses) {
    if (recording !== null) {
      let path = order.indexOf(this);
      if (path < 0) path = order.push(this) - 1;
      recording.push({
        path,
        points: Float64Array.from(points),
        active: active === null ? null : Array.from(active),
        poses: Float64Array.from(poses),
      });
    }
    return original.call(this, points, active, poses);
  };
  /** A simulation's paths in the order of their first compute in one step. */
  const pathsOf = async (warmStart: boolean): Promise<WrappedPath[]> => {
    const sim = await ModelSimulation.create(model, { hold, warmStart });
    recording = [];
    order = [];
    sim.step(1);
    recording = null;
    sim.free();
    return order;
  };
  const sim = await ModelSimulation.create(model, { hold, warmStart: false });
  for (const m of sim.muscleNames) sim.setExcitation(m, 0.2);
  sim.step(100);
  const steps = 200;
  const calls: Call[] = [];
  recording = calls;
  order = [];
  sim.step(steps);
  recording = null;
  sim.free();
  const recorded = order.length;
  const cold = await pathsOf(false);
  const warm = await pathsOf(true);
  /** Replays the run; returns CPU us a step, and each call's length and unit forces into `out` if given. */
  const replay = (paths: WrappedPath[], out: number[][] | null): number => {
    const c0 = process.cpuUsage();
    calls.forEach((c, i) => {
      const wp = paths[c.path]!;
      const length = original.call(wp, c.points, c.active, c.poses);
      const n = wp.forces();
      if (out !== null) out[i] = [length, ...wp.forceVector.subarray(0, 3 * n)];
    });
    const c = process.cpuUsage(c0);
    return (c.user + c.system) / steps;
  };
  const coldOut: number[][] = [];
  const warmOut: number[][] = [];
  replay(cold, coldOut);
  replay(warm, warmOut);
  const times = { cold: [] as number[], warm: [] as number[] };
  for (let r = 0; r < rounds; r++) {
    times.cold.push(replay(cold, null));
    times.warm.push(replay(warm, null));
  }
  let length = 0;
  let force = 0;
  let engaged = 0;
  coldOut.forEach((c, i) => {
    const w = warmOut[i]!;
    length = Math.max(length, Math.abs(w[0]! - c[0]!));
    if (w.length !== c.length) engaged++;
    else for (let k = 1; k < c.length; k++) force = Math.max(force, Math.abs(w[k]! - c[k]!));
  });
  const best = (x: number[]) => Math.min(...x).toFixed(0);
  const median = (x: number[]) => [...x].sort((a, b) => a - b)[x.length >> 1]!.toFixed(0);
  process.stdout.write(
    `load average ${loadavg()
      .map((x) => x.toFixed(2))
      .join(' ')}\n${file.replace(/.*\//, '')}: ${recorded} wrapped paths, ${steps} steps recorded\n` +
      `  cold start: ${best(times.cold)} us a step best, ${median(times.cold)} median (CPU)\n` +
      `  warm start: ${best(times.warm)} us a step best, ${median(times.warm)} median (CPU); against the cold ` +
      `start: lengths within ${length.toExponential(2)} m, unit forces ${force.toExponential(2)}, ${engaged} ` +
      `calls with other forces\n`,
  );
}
const fixture = loadWrapFixture();
const paths = [
  ...fixture.cases.map((c) => new FixturePath(c, 'path')),
  ...Object.keys(fixture.arm26.paths).map((m) => new FixturePath(fixture.arm26, m)),
  ...Object.keys(fixture.rajagopal.paths).map((m) => new FixturePath(fixture.rajagopal, m)),
  ...Object.keys(fixture.shoulder.paths).map((m) => new FixturePath(fixture.shoulder, m)),
];

/** Microseconds per update, wall-clock and CPU. */
function time(fp: FixturePath, repeats: number): { wall: number; cpu: number } {
  const samples = fp.fixture.samples;
  const c0 = process.cpuUsage();
  const t0 = performance.now();
  for (let r = 0; r < repeats; r++)
    for (const s of samples) {
      fp.compute(s);
      fp.path.forces();
    }
  const n = repeats * samples.length;
  const c = process.cpuUsage(c0);
  return { wall: ((performance.now() - t0) * 1000) / n, cpu: (c.user + c.system) / n };
}

for (const fp of paths) time(fp, 20); // warm-up
process.stdout.write(
  `load average ${loadavg()
    .map((x) => x.toFixed(2))
    .join(' ')}\n`,
);
for (const fp of paths) {
  const us: number[] = [];
  const cpu: number[] = [];
  for (let r = 0; r < rounds; r++) {
    const t = time(fp, 10);
    us.push(t.wall);
    cpu.push(t.cpu);
  }
  us.sort((a, b) => a - b);
  cpu.sort((a, b) => a - b);
  const label = ['arm26', 'rajagopal', 'shoulder'].includes(fp.fixture.name)
    ? `${fp.fixture.name} ${fp.name}`
    : fp.fixture.name;
  process.stdout.write(
    `${label.padEnd(32)} min ${us[0]!.toFixed(1).padStart(8)} us  median ${us[rounds >> 1]!.toFixed(1).padStart(8)} us  cpu min ${cpu[0]!.toFixed(1).padStart(8)} us\n`,
  );
}
