// Real-time factor of a model simulated headless (src/sim/modelSimulation.ts) and what one step costs: reading
// the bodies and coordinates back, the paths (of them WrappedPath's own wrapping), the muscles' dynamics, the
// tensions made forces (the wrapped muscles' generalized forces included), the joints' generalized forces as
// wrenches, and Rapier's step. Defaults: arm26 and Moco's subject_walk_scaled (Rajagopal 2016 scaled: 22 bodies, 80 muscles,
// 44 wrap objects), both as tests/fixtures/opensim/models/ ships them; any other model by path (.json as
// shipped there, or .osim). A floating root is held (pelvis fixed), every muscle excited at 0.2.
// Where ModelSimulation refuses the model, the refusal is printed; with --stand-in the bench then changes the
// model as each refusal asks and times what runs (a model of the same size, not the model itself): couplers
// dropped with their dependent coordinates held, a joint the construction refuses held; the muscles run as the
// file's classes. Prints, never asserts.
// Usage: npx tsx scripts/bench-model-speed.ts [--seconds S (1)] [--rounds N (5)] [--warm-up S (6)] [--stand-in]
//   [MODEL.json|MODEL.osim ...]
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { parseAnyModel } from '../src/model/load.ts';
import { MuscleSet } from '../src/model/muscle/muscleSet.ts';
import { parseOsim } from '../src/model/osim/parse.ts';
import { WrappedPath } from '../src/model/path/wrap/wrappedPath.ts';
import { MuscleGeometry } from '../src/model/ragdoll/muscleGeometry.ts';
import { type AnyModel, jointCoordinateNames } from '../src/model/schema.ts';
import { ModelLimits } from '../src/sim/modelLimits.ts';
import { ModelSimulation } from '../src/sim/modelSimulation.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const args = process.argv.slice(2);
const flag = (name: string, fallback: string) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1]! : fallback;
};
const seconds = Number(flag('seconds', '1'));
if (!(seconds > 0)) throw new Error(`--seconds must be a positive number, got ${flag('seconds', '')}`);
const standIn = args.includes('--stand-in');
const warmUp = Number(flag('warm-up', '6'));
if (!(warmUp >= 0)) throw new Error(`--warm-up must be a number of seconds >= 0, got ${flag('warm-up', '')}`);
const rounds = Number(flag('rounds', '5'));
if (!(Number.isInteger(rounds) && rounds > 0))
  throw new Error(`--rounds must be a positive integer, got ${flag('rounds', '')}`);
const files = args.filter(
  (a, i) =>
    !a.startsWith('--') &&
    args[i - 1] !== '--seconds' &&
    args[i - 1] !== '--rounds' &&
    args[i - 1] !== '--warm-up',
);
const models = files.length
  ? files
  : ['arm26.json', 'subject_walk_scaled.json'].map((f) => here(`../tests/fixtures/opensim/models/${f}`));
const print = (line: string) => process.stdout.write(`${line}\n`);

function load(file: string): AnyModel {
  const text = readFileSync(file, 'utf8');
  return file.endsWith('.osim') ? parseOsim(text, file) : parseAnyModel(JSON.parse(text));
}

/** One change a refusal asks for, or null when the bench knows none. */
function standInFor(
  model: AnyModel,
  message: string,
  hold: string[],
): { model: AnyModel; change: string } | null {
  if (/CoordinateCouplerConstraint /.test(message) && model.constraints?.length) {
    hold.push(...model.constraints.map((c) => c.dependent));
    return {
      model: { ...model, constraints: [] },
      change: `couplers dropped, held: ${model.constraints.map((c) => c.dependent).join(', ')}`,
    };
  }
  const joint = /^joint (\S+): its free coordinates \(([^)]*)\)/.exec(message);
  if (joint) {
    const names = joint[2]!.split(',').map((s) => s.trim());
    hold.push(...names);
    return { model, change: `joint ${joint[1]} held (${names.join(', ')})` };
  }
  return null;
}

/** Accumulated milliseconds per part, by wrapping methods of a class's prototype or an instance. */
const spent: Record<string, number> = {};
// The parts called once a step are timed in CPU (process.cpuUsage, about 1.3 us of CPU a reading here); the
// wrapped paths, called per muscle, by the wall clock, which a loaded machine inflates (scripts/bench-wrap.ts
// --run times them in CPU over a recorded run).

/** The methods the timers replaced, to put back once a model's split is printed. */
const replaced: { target: Record<string, unknown>; method: string; original: unknown }[] = [];
function timed(target: object, method: string, part: string, wall = false): void {
  const o = target as Record<string, (...a: unknown[]) => unknown>;
  const original = o[method]!;
  replaced.push({ target: o, method, original });
  spent[part] = 0;
  o[method] = wall
    ? function (this: unknown, ...a: unknown[]) {
        const t0 = performance.now();
        const r = original.apply(this, a);
        spent[part] = spent[part]! + performance.now() - t0;
        return r;
      }
    : function (this: unknown, ...a: unknown[]) {
        const c0 = process.cpuUsage();
        const r = original.apply(this, a);
        const c = process.cpuUsage(c0);
        spent[part] = spent[part]! + (c.user + c.system) / 1000;
        return r;
      };
}
function instrument(sim: ModelSimulation): void {
  timed(ModelSimulation.prototype, 'readState', 'readBack');
  timed(MuscleGeometry.prototype, 'updateLengths', 'paths');
  timed(WrappedPath.prototype, 'compute', 'wrap', true);
  timed(WrappedPath.prototype, 'forces', 'wrapForces', true);
  timed(MuscleGeometry.prototype, 'applyTensions', 'tensions');
  timed(ModelSimulation.prototype, 'applyWrappedForces', 'wrappedForces');
  timed(ModelSimulation.prototype, 'applyGeneralizedForces', 'joints');
  timed(MuscleSet.prototype, 'step', 'muscles');
  timed(ModelSimulation.prototype, 'poseFollowers', 'poseFollowers');
  timed(ModelSimulation.prototype, 'carryFollowers', 'carryFollowers');
  timed(ModelLimits.prototype, 'add', 'limits');
  timed(ModelSimulation.prototype, 'reframe', 'reframe');
  timed(ModelSimulation.prototype, 'moveAnchors', 'anchors');
  timed((sim as unknown as { rw: object }).rw, 'step', 'rapier');
}

/**
 * The timers taken out again: left in, they timed the next model's real-time blocks too (about 10% of
 * subject_walk_scaled's step after arm26).
 */
function uninstrument(): void {
  for (const r of replaced.splice(0).reverse()) r.target[r.method] = r.original;
}

async function create(file: string): Promise<{ sim: ModelSimulation; changes: string[] } | string> {
  let model = load(file);
  // A root joint of six coordinates floats: held, as the forward fixtures lock the pelvis.
  const root = model.joints.find((j) => !model.joints.some((k) => k.child === j.parent));
  const rootCoordinates = root ? jointCoordinateNames(root) : [];
  const hold = rootCoordinates.length === 6 ? [...rootCoordinates] : [];
  const changes: string[] = [];
  for (let attempt = 0; attempt < 8; attempt++) {
    try {
      const sim = await ModelSimulation.create(model, { hold: [...new Set(hold)] });
      return { sim, changes };
    } catch (e) {
      const message = e instanceof Error ? e.message.split('\n')[0]! : String(e);
      print(`  ModelSimulation refuses${changes.length ? ' the stand-in' : ''}: ${message}`);
      const next = standIn ? standInFor(model, message, hold) : null;
      if (next === null)
        return standIn ? 'no stand-in for that refusal' : 'run with --stand-in to time a stand-in';
      model = next.model;
      changes.push(next.change);
    }
  }
  return 'too many refusals';
}

print(
  `load average ${loadavg()
    .map((x) => x.toFixed(2))
    .join(' ')} (2 cores)`,
);
for (const file of models) {
  print(file.replace(/.*\//, ''));
  const made = await create(file);
  if (typeof made === 'string') {
    print(`  skipped (${made})`);
    continue;
  }
  const { sim, changes } = made;
  if (changes.length) print(`  stand-in, not the model: ${changes.join('; ')}`);
  for (const m of sim.muscleNames) sim.setExcitation(m, 0.2);
  const steps = Math.max(1, Math.round(seconds / sim.dt));
  // Warm-up, timed on its own: V8 optimizes the step's functions over the first 1000-2000 steps of
  // subject_walk_scaled (its optimizing compiler's background jobs for wrapCylinder and the coordinate fit take
  // hundreds of ms each on these 2 shared cores; CPU a step falls from about 2 ms to 0.4 ms by then, and was
  // still 1.1 ms at 3.5 s in a run at load 5), so blocks timed after 0.5 s, and some after 3 s, still paid for it.
  const warmSteps = Math.max(1, Math.round(warmUp / sim.dt));
  const wc0 = process.cpuUsage();
  const wt0 = performance.now();
  sim.step(warmSteps);
  const wc = process.cpuUsage(wc0);
  const warmWall = (performance.now() - wt0) / 1000;
  print(
    `  warm-up: rtf ${((warmSteps * sim.dt) / warmWall).toFixed(2)} wall, ` +
      `${((warmSteps * sim.dt * 1e6) / (wc.user + wc.system)).toFixed(2)} cpu (the first ${warmSteps} steps)`,
  );
  // Blocks of `seconds` each: their best and median (a loaded machine slows some blocks, not the code).
  const blocks: { wall: number; cpu: number }[] = [];
  for (let b = 0; b < rounds; b++) {
    const c0 = process.cpuUsage();
    const t0 = performance.now();
    sim.step(steps);
    const cpu = process.cpuUsage(c0);
    blocks.push({ wall: (performance.now() - t0) / 1000, cpu: (cpu.user + cpu.system) / 1e6 });
  }
  const simulated = steps * sim.dt;
  const rtf = (key: 'wall' | 'cpu') => {
    const r = blocks.map((x) => simulated / x[key]).sort((a, b) => b - a);
    return `${r[0]!.toFixed(2)} best, ${r[r.length >> 1]!.toFixed(2)} median`;
  };
  print(
    `  rtf ${rtf('wall')} wall; ${rtf('cpu')} cpu (${rounds} blocks of ${steps} steps of ${sim.dt * 1000} ms; ` +
      `this process's CPU, its GC and compiler threads included)`,
  );
  // Every block in order (wall / cpu): a slow block beside fast ones is the machine or the compiler, a trend the
  // motion.
  print(
    `  blocks: ${blocks.map((x) => `${(simulated / x.wall).toFixed(2)}/${(simulated / x.cpu).toFixed(2)}`).join(' ')}; ` +
      `load average now ${loadavg()
        .map((x) => x.toFixed(2))
        .join(' ')}`,
  );
  // The split, timed apart: the timers' own cost stays out of the real-time factor above.
  instrument(sim);
  for (const k of Object.keys(spent)) spent[k] = 0;
  const c1 = process.cpuUsage();
  sim.step(steps);
  const c2 = process.cpuUsage(c1);
  const total = (c2.user + c2.system) / 1000;
  const us = (ms: number) => `${((ms / steps) * 1000).toFixed(0)} us`;
  const s = spent as Record<string, number>;
  // applyWrappedForces calls applyTensions (when the model wraps), so the larger of the two is the forces' part.
  const forces = Math.max(s.wrappedForces!, s.tensions!);
  const frames = s.reframe! + s.anchors!;
  const parts =
    s.readBack! +
    s.paths! +
    forces +
    s.carryFollowers! +
    s.limits! +
    s.joints! +
    frames +
    s.muscles! +
    s.rapier!;
  print(
    `  CPU per step (instrumented, ${us(total)}; each timer adds about 3 us a call): read back ` +
      `${us(s.readBack!)} (of it the couplers' followers posed ${us(s.poseFollowers!)}), paths ${us(s.paths!)} ` +
      `(of it WrappedPath compute ${us(s.wrap!)} and forces ${us(s.wrapForces!)}, wall clock), muscles ${us(s.muscles!)}, ` +
      `tensions to forces ${us(forces)}, followers' forces carried ${us(s.carryFollowers!)}, limits ` +
      `${us(s.limits!)}, joints' generalized forces ${us(s.joints!)}, universal and screw frames and moving ` +
      `anchors ${us(frames)}, Rapier ${us(s.rapier!)}, rest ${us(total - parts)}`,
  );
  uninstrument();
  sim.free();
}
