// Times stepMuscle for every muscle of public/muscles.json, as the physics step calls it: the MTU lengths of
// the default pose (from the path code), moved by a small sinusoid so each step solves a fresh fiber equation.
// Run: npx tsx scripts/bench-muscle.ts [dt=1/240] [substeps=1]   (prints ns per muscle-step; not a test)

import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { forwardKinematics } from '../src/model/kinematics/forward.ts';
import { packBodyPoses, packCoordinates } from '../src/model/kinematics/packed.ts';
import { parseModel } from '../src/model/load.ts';
import {
  createMuscleOutput,
  createMuscleState,
  muscleParams,
  SIMULATION_RULES,
  type StepOptions,
  stepMuscle,
} from '../src/model/muscle/index.ts';
import { compilePaths } from '../src/model/path/compiled.ts';
import type { Preset } from '../src/model/preset.ts';

const model = parseModel(
  JSON.parse(readFileSync(fileURLToPath(new URL('../public/muscles.json', import.meta.url)), 'utf8')),
);
const dt = process.argv[2] ? Number(process.argv[2]) : 1 / 240;
const substeps = process.argv[3] ? Number(process.argv[3]) : 1;

const bodies = model.bodies.map((b) => b.name);
const coordinates = model.coordinates.map((c) => c.name);
const paths = compilePaths(model, bodies, coordinates);
const q0 = Object.fromEntries(model.coordinates.map((c) => [c.name, c.defaultValue]));
paths.update(packBodyPoses(forwardKinematics(model, q0), bodies), packCoordinates(model, q0, coordinates));
const rest = Float64Array.from(paths.lengths);
const n = model.muscles.length;

function run(preset: Preset, label: string, excitation: (m: number, step: number) => number): void {
  const params = model.muscles.map((m) => muscleParams(m, preset));
  const states = params.map((p, m) => createMuscleState(p, excitation(m, 0), rest[m]!, 'equilibrium'));
  const outs = params.map(() => createMuscleOutput());
  const options: StepOptions = { rules: SIMULATION_RULES, activationDynamics: true, substeps };
  let step = 0;
  const once = () => {
    step++;
    // MTU +-2% at 1.5 Hz with a phase per muscle: a moving pose, deterministic.
    const t = step * dt;
    for (let m = 0; m < n; m++) {
      const mtu = rest[m]! * (1 + 0.02 * Math.sin(2 * Math.PI * 1.5 * t + m));
      stepMuscle(params[m]!, states[m]!, excitation(m, step), mtu, dt, options, outs[m]!);
    }
  };
  for (let i = 0; i < 2000; i++) once(); // warm up
  const batches: number[] = [];
  const steps = 2000;
  for (let b = 0; b < 9; b++) {
    const t0 = performance.now();
    for (let i = 0; i < steps; i++) once();
    batches.push(((performance.now() - t0) * 1e6) / (steps * n));
  }
  batches.sort((a, b) => a - b);
  let force = 0;
  for (const o of outs) force += o.tendonForce;
  process.stdout.write(
    `${preset.padEnd(7)} ${label.padEnd(26)} best ${batches[0]!.toFixed(0)} ns, median ${batches[4]!.toFixed(0)} ns` +
      ` per muscle-step (${((batches[4]! * n) / 1000).toFixed(1)} us per step for ${n}; sum F_T ${force.toFixed(0)} N)\n`,
  );
}

process.stdout.write(`${n} muscles, dt ${dt.toFixed(6)} s, ${substeps} sub-step(s), section 4.1 rules on\n`);
for (const preset of ['opensim', 'seed'] as const) {
  for (const u of [0.01, 0.1, 0.5, 1]) run(preset, `excitation ${u}`, () => u);
  // Excitations switching every 0.25 s between 0.01 and 1, staggered: activation dynamics always busy.
  run(preset, 'excitation switching', (m, s) => ((Math.floor((s * dt) / 0.25) + m) % 2 === 0 ? 1 : 0.01));
}
