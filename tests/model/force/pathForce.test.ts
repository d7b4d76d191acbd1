// Ligament and PathSpring against OpenSim 4.6 (tests/fixtures/opensim/forces.json, written by
// scripts/reference/forces.py): at each state, the tension from OpenSim's path length and lengthening speed
// (getTension), and the path's length and computeMomentArm about every coordinate from the project's geometry at
// OpenSim's coordinates (the generalized force per unit tension the simulation applies). opensim-core's toy
// ligament models (four Ligaments of a SimmSpline curve between two blocks on a pin: slack at every pin angle,
// as their points lie at the pin's distance on both blocks) and the generator's PathSpring (over a wrap cylinder)
// and Ligament (OpenSim's default curve, the file giving none).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { pathForceLaw, pathForceTension } from '../../../src/model/force/pathForce.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import { geometryAt } from '../../../src/model/path/geometry.ts';
import type { AnyModel, AnyMuscle } from '../../../src/model/schema.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
interface PathValues {
  length: number;
  speed: number;
  tension: number;
  moment_arms: Record<string, number>;
}
interface StateRow {
  q: Record<string, number>;
  forces: Record<string, PathValues | Record<string, number>>;
}
const fixture = JSON.parse(readFileSync(here('../../fixtures/opensim/forces.json'), 'utf8')) as {
  states: Record<string, StateRow[]>;
};

function compare(file: string) {
  const model = parseOsim(readFileSync(here(`../../fixtures/opensim/forces/${file}`), 'utf8'), file);
  const forces = model.pathForces!;
  // The geometry reads a muscle's name, path and wraps, which a path force has.
  const paths: AnyModel = { ...model, muscles: forces as unknown as AnyMuscle[] };
  const bare: AnyModel = { ...paths, muscles: paths.muscles.map(({ wraps: _, ...m }) => m as AnyMuscle) };
  const worst = { tension: 0, length: 0, momentArm: 0, taut: 0, wrapped: 0 };
  for (const row of fixture.states[file]!) {
    const g = geometryAt(paths, row.q);
    const straight = geometryAt(bare, row.q);
    forces.forEach((f, k) => {
      const want = row.forces[f.name] as PathValues;
      const t = pathForceTension(pathForceLaw(f), want.length, want.speed);
      worst.tension = Math.max(
        worst.tension,
        Math.abs(t - want.tension) / Math.max(1, Math.abs(want.tension)),
      );
      if (want.tension > 0) worst.taut++;
      const m = paths.muscles[k]!;
      if (straight.length(bare.muscles[k]!) - g.length(m) < -1e-9) worst.wrapped++;
      worst.length = Math.max(worst.length, Math.abs(g.length(m) - want.length));
      const arms = g.momentArms(m);
      for (const [c, arm] of Object.entries(want.moment_arms)) {
        worst.momentArm = Math.max(worst.momentArm, Math.abs((arms[c] ?? 0) - arm));
      }
    });
  }
  return worst;
}

describe('Ligament and PathSpring against OpenSim 4.6', () => {
  it("gives the toy ligament models' lengths, moment arms and (zero) tensions", () => {
    for (const file of ['toyLigamentModel.osim', 'std_toyLigamentModelScaled.osim']) {
      const w = compare(file);
      expect(w.taut).toBe(0);
      expect(w.tension).toBe(0);
      expect(w.length).toBeLessThan(1e-15);
      expect(w.momentArm).toBeLessThan(1e-15);
    }
  });

  it("gives the synthetic PathSpring's and default-curve Ligament's tensions, lengths and moment arms", () => {
    const w = compare('forces_synthetic.osim');
    expect(w.taut).toBeGreaterThan(100);
    expect(w.wrapped).toBeGreaterThan(10);
    expect(w.tension).toBeLessThan(1e-14);
    expect(w.length).toBeLessThan(1e-15);
    expect(w.momentArm).toBeLessThan(1e-15);
  });

  it('is slack at and below the resting length, and a PathSpring damps only while stretched', () => {
    const spring = pathForceLaw({
      kind: 'PathSpring',
      name: 's',
      path: [],
      restingLength: 0.3,
      stiffness: 400,
      dissipation: 0.5,
    });
    expect(pathForceTension(spring, 0.3, 2)).toBe(0);
    expect(pathForceTension(spring, 0.25, -2)).toBe(0);
    expect(pathForceTension(spring, 0.4, 0)).toBeCloseTo(40, 12);
    expect(pathForceTension(spring, 0.4, 1)).toBeCloseTo(60, 12);
  });
});
