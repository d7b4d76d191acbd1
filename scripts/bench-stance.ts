// The standing controller's figures (pelvis free, muscles only), printed, never asserted:
// - quiet standing per preset: fall or not, COM drift (horizontal distance from the start at the end) and sway
//   (RMS of the horizontal COM about its mean after the first 10 s);
// - squat (hips 45 deg, knees -60 deg) and single-leg stance (right hip 45, right knee -60): the worst target
//   error over the last second, and the controller's report; single-leg stance from t = 0 and with its targets
//   set after 1, 2, 5 and 10 s of quiet standing (right leg up, and its mirror from t = 0 and 2 s): when the lift
//   came, fall or not and the worst target error over the last second of the 10 s after the targets;
// - pushes at the pelvis for 0.1 s from quiet standing, per direction: the largest impulse survived in 2.5 N s
//   steps (no fall, i.e. COM height above 0.8 of the start's, and the COM back within 5 cm 5 s later);
// - cost: the control tick (median, p99, in Node) and the whole loop's real-time factor.
// Run: npx tsx scripts/bench-stance.ts [--seconds 60] [--presets seed,opensim] [--pushes true] [--balance stance|qp]
//   [--only quiet,free,squat,one,mid,push] [--subtalar true] (feet on the ankle and subtalar joints)
//   [--solver SxP] (Rapier's solver substeps and PGS iterations in each, e.g. 3x16; default the Simulation's, or what
//   the balance needs: balance.ts solverIterationsFor)
//   [--interval N] (steps a control tick; default the controller's)
//   [--nudges 0,0.001,-0.001,0.01,-0.01] (the single-leg cases of mid again under each pelvis nudge: N s over 0.1
//   s from 0.5 s, positive forward, 0 none; a count of the cases standing within 5 deg per nudge and in all)
//   [--gains JSON] (the whole-body QP's gains, any subset of WholeBodyGains, e.g. '{"momentumWeight":10}')
//   [--options JSON|robust] (more of the controller's options: forceVelocity, gains (the joint feedback's), ...;
//   robust: QP_ROBUST_OPTIONS)
//   [--cases r0,r1,r2,r5,r10,l0,l2] (which of mid's cases: the side up and when its targets are set, s)
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { DEFAULT_BALANCE, solverIterationsFor } from '../src/control/balance.ts';
import {
  type Balance,
  PoseController,
  type PoseControllerOptions,
  QP_ROBUST_OPTIONS,
} from '../src/control/poseController.ts';
import { DEFAULT_WHOLE_BODY_GAINS, type WholeBodyGains } from '../src/control/wholeBody.ts';
import { parseModel } from '../src/model/load.ts';
import type { Preset } from '../src/model/preset.ts';
import { Simulation } from '../src/sim/simulation.ts';

const model = parseModel(
  JSON.parse(readFileSync(fileURLToPath(new URL('../public/muscles.json', import.meta.url)), 'utf8')),
);
const args = process.argv.slice(2);
const flag = (name: string, fallback: string) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1]! : fallback;
};
const SECONDS = Number(flag('seconds', '60'));
const PRESETS = flag('presets', 'seed,opensim').split(',') as Preset[];
const PUSHES = flag('pushes', 'true') === 'true';
const BALANCE = flag('balance', DEFAULT_BALANCE) as Balance;
const SUBTALAR = flag('subtalar', 'false') === 'true';
const ONLY = flag('only', 'quiet,free,squat,one,mid,push').split(',');
const SOLVER = flag('solver', '');
const INTERVAL = flag('interval', '');
if (INTERVAL !== '' && !(Number.isInteger(Number(INTERVAL)) && Number(INTERVAL) >= 1))
  throw new Error(`--interval must be a whole number of steps >= 1, got '${INTERVAL}'`);
const jsonFlag = (name: string): Record<string, unknown> => {
  const text = flag(name, '{}');
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch {
    throw new Error(`--${name} must be a JSON object, got '${text}'`);
  }
  if (typeof value !== 'object' || value === null || Array.isArray(value))
    throw new Error(`--${name} must be a JSON object, got '${text}'`);
  return value as Record<string, unknown>;
};
const GAINS = jsonFlag('gains');
const unknownGain = Object.keys(GAINS).find(
  (k) => !(k in DEFAULT_WHOLE_BODY_GAINS) || typeof GAINS[k] !== 'number',
);
if (unknownGain !== undefined)
  throw new Error(
    `--gains takes numbers for ${Object.keys(DEFAULT_WHOLE_BODY_GAINS).join(', ')}, got '${unknownGain}'`,
  );
const OPTIONS: PoseControllerOptions =
  flag('options', '{}') === 'robust' ? QP_ROBUST_OPTIONS : jsonFlag('options');
const NUDGES = flag('nudges', '0').split(',').map(Number);
if (NUDGES.some((v) => !Number.isFinite(v)))
  throw new Error(`--nudges must be impulses in N s separated by commas, got '${flag('nudges', '')}'`);
const MID_CASES = [
  ['r', 0],
  ['r', 1],
  ['r', 2],
  ['r', 5],
  ['r', 10],
  ['l', 0],
  ['l', 2],
] as const;
const CASES = flag('cases', MID_CASES.map(([s, t]) => `${s}${t}`).join(',')).split(',');
const unknownCase = CASES.find((c) => !MID_CASES.some(([s, t]) => `${s}${t}` === c));
if (unknownCase !== undefined)
  throw new Error(
    `--cases takes ${MID_CASES.map(([s, t]) => `${s}${t}`).join(', ')} (the side up, when set), got '${unknownCase}'`,
  );
/** s and s: a nudge's start and duration. */
const NUDGE_AT = 0.5;
const NUDGE_DURATION = 0.1;
/** rad: a single-leg case stands when its targets are within this over the last second, no fall. */
const STANDS_WITHIN = (5 * Math.PI) / 180;
const solverMatch = /^(\d+)x(\d+)$/.exec(SOLVER);
if (SOLVER !== '' && !solverMatch)
  throw new Error(`--solver must be SxP (substeps x PGS iterations), got '${SOLVER}'`);
const solver = solverMatch
  ? { solverIterations: Number(solverMatch[1]), pgsIterations: Number(solverMatch[2]) }
  : { solverIterations: solverIterationsFor(BALANCE, SUBTALAR) };
const DEG = Math.PI / 180;
const print = (line: string) => process.stdout.write(`${line}\n`);

interface Outcome {
  fell: number | null;
  /** When the lift began (the COM over the support foot, s), null: never. */
  lift: number | null;
  drift: number;
  sway: number;
  worst: number;
  problem: string | null;
  tickMedianUs: number;
  tickP99Us: number;
  rtf: number;
}

async function run(
  preset: Preset,
  seconds: number,
  targets: Record<string, number>,
  push?: { at: number; force: [number, number, number]; duration?: number },
  timeTicks = false,
  targetsAt = 0,
): Promise<Outcome> {
  const sim = await Simulation.create(model, { preset, pelvis: 'free', subtalar: SUBTALAR, ...solver });
  const c = new PoseController(model, sim, {
    balance: BALANCE,
    ...OPTIONS,
    wholeBodyGains: GAINS as Partial<WholeBodyGains>,
    ...(INTERVAL === '' ? {} : { interval: Number(INTERVAL) }),
  });
  if (targetsAt === 0) c.setTargets(targets);
  const com = new Float64Array(6);
  const start = Float64Array.from(sim.centreOfMass(com));
  const ticks: number[] = [];
  const xs: number[] = [];
  const zs: number[] = [];
  let fell: number | null = null;
  let lift: number | null = null;
  let worst = 0;
  const t0 = performance.now();
  const steps = Math.round(seconds / sim.dt);
  for (let i = 0; i < steps; i++) {
    if (targetsAt > 0 && sim.steps === Math.round(targetsAt / sim.dt)) c.setTargets(targets);
    if (push && sim.steps === Math.round(push.at / sim.dt))
      sim.push('pelvis', push.force, push.duration ?? 0.1);
    if (timeTicks && sim.steps % c.interval === 0 && sim.steps > 0) {
      const a = performance.now();
      c.tick();
      ticks.push(performance.now() - a);
      sim.step(1);
    } else {
      c.step(1);
    }
    if (lift === null && c.stance && c.stance.support !== 'both' && c.stance.overSupport) lift = sim.time;
    sim.centreOfMass(com);
    if (fell === null && com[1]! < 0.8 * start[1]!) {
      fell = sim.time;
      break;
    }
    if (sim.time > 10 && i % 5 === 0) {
      xs.push(com[0]!);
      zs.push(com[2]!);
    }
    if (sim.time > seconds - 1) {
      for (const [name, want] of Object.entries(targets))
        worst = Math.max(worst, Math.abs(sim.coordinate(name) - want));
    }
  }
  const wall = (performance.now() - t0) / 1000;
  const mean = (v: number[]) => v.reduce((s, x) => s + x, 0) / Math.max(1, v.length);
  const mx = mean(xs);
  const mz = mean(zs);
  const sway = Math.sqrt(mean(xs.map((x, i) => (x - mx) ** 2 + (zs[i]! - mz) ** 2)));
  ticks.sort((a, b) => a - b);
  const out: Outcome = {
    fell,
    lift,
    drift: Math.hypot(com[0]! - start[0]!, com[2]! - start[2]!),
    sway,
    worst: worst / DEG,
    problem: c.stance?.problem ?? null,
    tickMedianUs: 1000 * (ticks[Math.floor(ticks.length / 2)] ?? Number.NaN),
    tickP99Us: 1000 * (ticks[Math.floor(ticks.length * 0.99)] ?? Number.NaN),
    rtf: (sim.steps * sim.dt) / wall,
  };
  sim.free();
  return out;
}

const cm = (m: number) => (100 * m).toFixed(2);
print(
  `load_avg_1m=${loadavg()[0]!.toFixed(2)} balance=${BALANCE}${Object.keys(GAINS).length > 0 ? ` gains=${JSON.stringify(GAINS)}` : ''}${Object.keys(OPTIONS).length > 0 ? ` options=${JSON.stringify(OPTIONS)}` : ''}${INTERVAL === '' ? '' : ` interval=${INTERVAL}`}${SOLVER === '' ? '' : ` solver=${SOLVER}`}`,
);
for (const preset of PRESETS) {
  // Untimed: V8 tiers the controller's and Rapier's code up first (a cold start puts JIT pauses in the p99).
  await run(preset, 5, {});
  if (ONLY.includes('quiet')) {
    const quiet = await run(preset, SECONDS, {}, undefined, true);
    print(
      `${preset} quiet ${SECONDS} s: fell=${quiet.fell ?? 'no'} drift=${cm(quiet.drift)} cm sway_rms=${cm(quiet.sway)} cm tick_median=${quiet.tickMedianUs.toFixed(0)} us tick_p99=${quiet.tickP99Us.toFixed(0)} us rtf(with tick timing)=${quiet.rtf.toFixed(2)}`,
    );
  }
  if (ONLY.includes('free')) {
    const free = await run(preset, 20, {});
    print(`${preset} quiet 20 s, loop untimed: rtf=${free.rtf.toFixed(2)}`);
  }
  if (ONLY.includes('squat')) {
    const squat = await run(preset, 10, {
      hip_flexion_r: 45 * DEG,
      hip_flexion_l: 45 * DEG,
      knee_angle_r: -60 * DEG,
      knee_angle_l: -60 * DEG,
    });
    print(
      `${preset} squat 10 s: fell=${squat.fell ?? 'no'} worst_last_1s=${squat.worst.toFixed(2)} deg drift=${cm(squat.drift)} cm`,
    );
  }
  if (ONLY.includes('one')) {
    const one = await run(preset, 10, { hip_flexion_r: 45 * DEG, knee_angle_r: -60 * DEG });
    print(
      `${preset} single leg 10 s: fell=${one.fell ?? 'no'} worst_last_1s=${one.worst.toFixed(2)} deg problem=${one.problem ?? 'none'}`,
    );
  }
  if (ONLY.includes('mid')) {
    let stoodAll = 0;
    let casesAll = 0;
    for (const nudge of NUDGES) {
      let stood = 0;
      let cases = 0;
      const f = nudge / NUDGE_DURATION;
      const push =
        nudge === 0
          ? undefined
          : { at: NUDGE_AT, force: [f, 0, 0] as [number, number, number], duration: NUDGE_DURATION };
      for (const [side, at] of MID_CASES) {
        if (!CASES.includes(`${side}${at}`)) continue;
        const o = await run(
          preset,
          at + 10,
          { [`hip_flexion_${side}`]: 45 * DEG, [`knee_angle_${side}`]: -60 * DEG },
          push,
          false,
          at,
        );
        const lift =
          o.lift === null ? 'none' : `${o.lift.toFixed(2)} s (${(o.lift - at).toFixed(2)} s after)`;
        cases++;
        if (o.fell === null && o.worst * DEG <= STANDS_WITHIN) stood++;
        print(
          `${preset} single leg (${side === 'r' ? 'right' : 'left'} up) set at ${at} s${nudge === 0 ? '' : ` nudge ${nudge} N s`}: lift=${lift} fell=${o.fell ?? 'no'} worst_last_1s=${o.worst.toFixed(2)} deg problem=${o.problem ?? 'none'}`,
        );
      }
      print(
        `${preset} single leg${nudge === 0 ? '' : ` nudge ${nudge} N s`}: ${stood} of ${cases} stand within 5 deg`,
      );
      stoodAll += stood;
      casesAll += cases;
    }
    if (NUDGES.length > 1)
      print(`${preset} single leg, every nudge: ${stoodAll} of ${casesAll} stand within 5 deg`);
  }
  if (!PUSHES || !ONLY.includes('push')) continue;
  for (const [name, dir] of [
    ['forward', [1, 0, 0]],
    ['backward', [-1, 0, 0]],
    ['left', [0, 0, -1]],
    ['right', [0, 0, 1]],
  ] as const) {
    let survived = 0;
    for (let impulse = 2.5; impulse <= 60; impulse += 2.5) {
      const f = impulse / 0.1;
      const o = await run(preset, 6.5, {}, { at: 1.5, force: [dir[0] * f, dir[1] * f, dir[2] * f] });
      if (o.fell !== null || o.drift > 0.05) break;
      survived = impulse;
    }
    print(
      `${preset} push ${name}: largest survived ${survived} N s (0.1 s at ${(survived * 10).toFixed(0)} N)`,
    );
  }
}
