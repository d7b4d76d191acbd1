// The project's forward dynamics against OpenSim 4.6's on any models (scripts/reference/forward_sweep.py writes
// the reference): each model with its floating root held as the reference held it, every muscle at the
// reference's excitation, clamped ranges not held (as OpenSim's forward dynamics), 2 s from the default pose at
// rest; per model the worst difference of a free coordinate's mean over the last 0.5 s (deg, mm) and where,
// against the 5 deg and 5 mm; a model the reader refuses or whose run diverges, with its message.
// Prints, never asserts (the distribution's models are not shipped; tests/opensim/forwardModels.test.ts holds
// cases of a few of them).
// Run: npx tsx scripts/forward-sweep.ts REFERENCE.json MODELS-DIR
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseOsim } from '../src/model/osim/parse.ts';
import { ModelSimulation } from '../src/sim/modelSimulation.ts';

interface Reference {
  opensim_version: string;
  excitation: number;
  duration_s: number;
  models: Record<
    string,
    {
      error?: string;
      root_locked?: string[];
      translational?: string[];
      last_half_second_mean?: Record<string, number>;
    }
  >;
}

/** The bar for a steady state: deg, mm. */
const BAR_DEG = 5;
const BAR_MM = 5;
const MEAN_WINDOW = 0.5;
const SAMPLE_DT = 0.01;

const print = (line: string) => process.stdout.write(`${line}\n`);
const [referenceFile, directory] = process.argv.slice(2);
if (referenceFile === undefined || directory === undefined) {
  process.stderr.write('usage: npx tsx scripts/forward-sweep.ts REFERENCE.json MODELS-DIR\n');
  process.exit(2);
}
const reference = JSON.parse(readFileSync(referenceFile, 'utf8')) as Reference;
const DEG = 180 / Math.PI;
let compared = 0;
let within = 0;
print(
  `OpenSim ${reference.opensim_version}, every muscle at ${reference.excitation}: model | worst rotation (deg) | worst translation (mm)`,
);
for (const [name, entry] of Object.entries(reference.models)) {
  if (entry.error !== undefined || entry.last_half_second_mean === undefined) {
    print(`${name} | OpenSim fails: ${entry.error}`);
    continue;
  }
  let sim: ModelSimulation;
  try {
    const model = parseOsim(readFileSync(join(directory, name), 'utf8'), name);
    const excitations = Object.fromEntries(model.muscles.map((m) => [m.name, reference.excitation]));
    sim = await ModelSimulation.create(model, {
      hold: entry.root_locked ?? [],
      excitations,
      limitClamped: false,
    });
  } catch (e) {
    print(`${name} | refused: ${(e as Error).message}`);
    continue;
  }
  const steps = Math.round(reference.duration_s / sim.dt);
  const from = Math.round((reference.duration_s - MEAN_WINDOW) / sim.dt);
  const every = Math.round(SAMPLE_DT / sim.dt);
  const sums = new Float64Array(sim.coordinateNames.length);
  const q = new Float64Array(sim.coordinateNames.length);
  let n = 0;
  try {
    for (let s = 1; s <= steps; s++) {
      sim.step(1);
      if (s >= from && s % every === 0) {
        sim.coordinates(q);
        for (let k = 0; k < q.length; k++) sums[k] = sums[k]! + q[k]!;
        n++;
      }
    }
  } catch (e) {
    print(`${name} | stopped: ${(e as Error).message}`);
    sim.free();
    continue;
  }
  const held = new Set(entry.root_locked ?? []);
  let rotation = 0;
  let translation = 0;
  let whereRotation = '';
  let whereTranslation = '';
  sim.coordinateNames.forEach((c, k) => {
    if (held.has(c)) return;
    const d = Math.abs(sums[k]! / n - entry.last_half_second_mean![c]!);
    if (entry.translational?.includes(c)) {
      if (d > translation) [translation, whereTranslation] = [d, c];
    } else if (d > rotation) [rotation, whereRotation] = [d, c];
  });
  sim.free();
  compared++;
  const ok = rotation * DEG <= BAR_DEG && translation * 1000 <= BAR_MM;
  if (ok) within++;
  print(
    `${name} | ${(rotation * DEG).toFixed(3)} (${whereRotation}) | ${(translation * 1000).toFixed(3)} (${whereTranslation})${ok ? '' : ' | beyond the bar'}`,
  );
}
print(`${compared} models compared: ${within} within ${BAR_DEG} deg and ${BAR_MM} mm`);
