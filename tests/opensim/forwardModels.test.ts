// Agreement with OpenSim 4.6 forward dynamics on models other than gait2392, simulated body for body
// (src/sim/modelSimulation.ts; tests/fixtures/opensim/forward_models.json, scripts/reference/forward_models.py):
// constant excitations from the default pose, 2 s, the file's own locks plus each case's (gait2354: pelvis,
// lumbar, subtalar, mtp, as forward.py locks gait2392; the tug of war's block and arm26 as their files are). Every unheld coordinate's mean over the last 0.5 s,
// sampled every 0.01 s as OpenSim reported it, within the case's bound (deg; mm for translations): the worst
// reached, measured, with a little room. The issue asks for 5 deg and 5 mm.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { loadFixtureModel } from '../helpers/model.ts';

interface Case {
  name: string;
  model: string;
  locked: string[];
  excitations: Record<string, number>;
  columns: string[];
  translational: string[];
  last_half_second_mean: Record<string, number>;
}
const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/forward_models.json', import.meta.url)), 'utf8'),
) as { opensim_version: string; settings: { duration_s: number }; cases: Case[] };

/** The cases run here and their bounds: degrees for rotations, millimetres for translations (measured worst). */
const BOUNDS: Readonly<Record<string, { deg: number; mm: number }>> = {
  // The block on its clamped slider: 0.6 micrometres (muscle2 stronger), 0.05 (muscle1).
  tug_of_war_muscle1: { deg: 0, mm: 0.002 },
  tug_of_war_muscle2: { deg: 0, mm: 0.002 },
  // arm26 over its wrap cylinders and ellipsoids: shoulder 0.120 deg (biceps), 0.081 deg (triceps).
  arm26_biceps: { deg: 0.15, mm: 0 },
  arm26_triceps: { deg: 0.1, mm: 0 },
  // Worst: hip rotation R, 3.50 deg (a slow swing OpenSim's hip also makes over the window, -44 to -110 deg).
  gait2354_hamstrings: { deg: 3.7, mm: 0 },
  // Worst: hip rotation R, 0.85 deg.
  gait2354_iliopsoas_soleus: { deg: 1.0, mm: 0 },
};
const DEG = 180 / Math.PI;

/** Per unheld coordinate: our mean over the last 0.5 s minus OpenSim's, rad or m. */
async function lastHalfSecondErrors(
  c: Case,
): Promise<{ name: string; error: number; translational: boolean }[]> {
  const model = loadFixtureModel(c.model.replace(/\.osim$/, ''));
  const sim = await ModelSimulation.create(model, { hold: c.locked, excitations: c.excitations });
  const held = new Set([...c.locked, ...model.coordinates.filter((x) => x.locked).map((x) => x.name)]);
  const every = Math.round(0.01 / sim.dt);
  const steps = Math.round(fixture.settings.duration_s / sim.dt);
  const from = Math.round((fixture.settings.duration_s - 0.5) / sim.dt);
  const sums = new Float64Array(sim.coordinateNames.length);
  let n = 0;
  const q = new Float64Array(sim.coordinateNames.length);
  for (let s = 1; s <= steps; s++) {
    sim.step(1);
    if (s >= from && s % every === 0) {
      sim.coordinates(q);
      for (let i = 0; i < q.length; i++) sums[i] = sums[i]! + q[i]!;
      n++;
    }
  }
  sim.free();
  return sim.coordinateNames
    .filter((name) => !held.has(name))
    .map((name) => ({
      name,
      error: sums[sim.coordinateNames.indexOf(name)]! / n - c.last_half_second_mean[name]!,
      translational: c.translational.includes(name),
    }));
}

describe('agreement with OpenSim forward dynamics, any model', () => {
  it('is OpenSim 4.6, with every case this file bounds', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
    const names = fixture.cases.map((c) => c.name);
    for (const name of Object.keys(BOUNDS)) expect(names).toContain(name);
  });

  for (const [name, bound] of Object.entries(BOUNDS)) {
    const within = [bound.deg > 0 ? `${bound.deg} deg` : '', bound.mm > 0 ? `${bound.mm} mm` : ''].filter(
      Boolean,
    );
    it(`${name}: last 0.5 s means within ${within.join(', ')}`, async () => {
      const c = fixture.cases.find((x) => x.name === name)!;
      const errors = await lastHalfSecondErrors(c);
      expect(errors.length).toBeGreaterThan(0);
      for (const e of errors) {
        if (e.translational) expect(Math.abs(e.error) * 1000, e.name).toBeLessThan(bound.mm);
        else expect(Math.abs(e.error) * DEG, e.name).toBeLessThan(bound.deg);
      }
    });
  }
});
