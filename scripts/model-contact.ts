// Ground contact and clamped ranges of models simulated body for body (src/sim/modelGround.ts,
// src/sim/modelLimits.ts), every muscle at --excitation U (default 0: off), for S simulated seconds: with the root free on the ground (dropped
// --drop m), how far the contact boxes went into the ground at worst and at the end; and, root free on the
// ground and root held, how far past its clamped range each rotational coordinate went (the worst four, deg),
// with the limits on and off (limitClamped false, as OpenSim 4.6's forward dynamics). Prints, never asserts.
// Run: npx tsx scripts/model-contact.ts [--seconds S] [--drop M] [--excitation U] [--models gait2354_simbody,...]
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { rootCoordinates } from '../src/host/modelMode.ts';
import { parseAnyModel, parseModel } from '../src/model/load.ts';
import type { AnyModel } from '../src/model/schema.ts';
import { ModelSimulation, type ModelSimulationOptions } from '../src/sim/modelSimulation.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const args = process.argv.slice(2);
const flag = (name: string, fallback: string) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1]! : fallback;
};
const seconds = Number(flag('seconds', '2'));
const drop = Number(flag('drop', '0.03'));
const excitation = Number(flag('excitation', '0'));
const names = flag('models', 'gait2354_simbody,gait2392,subject_walk_scaled').split(',');
const DEG = 180 / Math.PI;
const print = (line: string) => process.stdout.write(`${line}\n`);

function load(name: string): AnyModel {
  if (name === 'gait2392')
    return parseModel(JSON.parse(readFileSync(here('../public/muscles.json'), 'utf8')));
  const file = here(`../tests/fixtures/opensim/models/${name}.json`);
  return parseAnyModel(JSON.parse(readFileSync(file, 'utf8')));
}

async function measure(model: AnyModel, options: ModelSimulationOptions) {
  const excitations = Object.fromEntries(model.muscles.map((m) => [m.name, excitation]));
  const sim = await ModelSimulation.create(model, { ...options, excitations });
  const steps = Math.round(seconds / sim.dt);
  const q = new Float64Array(sim.coordinateNames.length);
  const excess = new Map<string, number>();
  let deepest = 0;
  let finite = true;
  const t0 = performance.now();
  for (let s = 1; s <= steps; s++) {
    sim.step(1);
    sim.coordinates(q);
    if (!q.every(Number.isFinite)) finite = false;
    if (sim.ground) deepest = Math.min(deepest, sim.lowestContactPoint() - sim.ground.height);
    model.coordinates.forEach((c, i) => {
      if (!c.clamped || c.motionType !== 'rotational') return;
      const x = Math.max(0, c.range[0] - q[i]!, q[i]! - c.range[1]);
      excess.set(c.name, Math.max(excess.get(c.name) ?? 0, x));
    });
  }
  const wall = (performance.now() - t0) / 1000;
  const rest = sim.ground ? sim.lowestContactPoint() - sim.ground.height : Number.NaN;
  sim.free();
  const worst = [...excess]
    .sort((a, b) => b[1] - a[1])
    .slice(0, 4)
    .map(([n, x]) => `${n} ${(x * DEG).toFixed(2)}`)
    .join(', ');
  return { deepest, rest, worst, finite, rtf: seconds / wall };
}

print(
  `load average ${loadavg()
    .map((l) => l.toFixed(1))
    .join(' ')}; ${seconds} s, dropped ${drop} m`,
);
for (const name of names) {
  const model = load(name);
  for (const limitClamped of [true, false]) {
    const free = await measure(model, { ground: { clearance: drop }, limitClamped });
    const held = await measure(model, { hold: rootCoordinates(model), limitClamped });
    const limits = limitClamped ? 'limits on ' : 'limits off';
    print(
      `${name} ${limits} | ground: deepest ${(free.deepest * 1000).toFixed(1)} mm, at the end ${(free.rest * 1000).toFixed(1)} mm, finite ${free.finite}, rtf ${free.rtf.toFixed(2)}; past clamped ranges (deg): ${free.worst || '-'} | root held: ${held.worst || '-'}, finite ${held.finite}`,
    );
  }
}
