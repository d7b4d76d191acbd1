// Models with massless moving bodies, which Simbody takes as they are where the bodies they carry keep the mass
// matrix regular and Rapier's dynamic bodies cannot be: each such engine body gets a mass floor (description.ts
// floorMasses, engineInertia.ts MASS_FLOOR) and the world more solver substeps (MODEL_FLOOR_SOLVER_ITERATIONS);
// against OpenSim 4.6's forward dynamics of the same files (tests/fixtures/opensim/massless.json,
// scripts/reference/massless.py, integrator accuracy 1e-8).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { describeMultibody } from '../../src/model/multibody/description.ts';
import { MASS_FLOOR } from '../../src/model/multibody/engineInertia.ts';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
interface Case {
  model: string;
  columns: string[];
  rows: number[][];
}
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/massless.json'), 'utf8')) as {
  leaf_message: string;
  cases: Record<string, Case>;
};
const read = (file: string) => parseOsim(readFileSync(here(`../fixtures/opensim/${file}`), 'utf8'), file);

/** The worst distance from OpenSim's coordinates (per column) up to `until` seconds, sampled every 0.01 s. */
async function worst(c: Case, until: number): Promise<number[]> {
  const sim = await ModelSimulation.create(read(c.model), { limitClamped: false });
  const index = c.columns.slice(1).map((n) => sim.description.tree.coordinateIndex.get(n)!);
  const steps = Math.round(0.01 / sim.dt);
  const out = index.map(() => 0);
  for (const row of c.rows.slice(1)) {
    if (row[0]! > until + 1e-9) break;
    sim.step(steps);
    const q = sim.coordinates();
    index.forEach((i, k) => {
      out[k] = Math.max(out[k]!, Math.abs(q[i]! - row[k + 1]!));
    });
  }
  sim.free();
  return out;
}

describe('massless moving bodies against OpenSim 4.6', () => {
  it('swings a rod on a gimbal of two pins whose middle body has no mass as OpenSim does', async () => {
    const d = describeMultibody(read('massless/gimbal_pendulum.osim'));
    const gimbal = d.bodies.find((b) => b.name === 'gimbal')!;
    expect(gimbal.floor).toBeCloseTo(MASS_FLOOR * 1, 15);
    // Measured: within 3.5e-4 rad (yaw) and 1.8e-4 (pitch) over 2 s, the rod swinging 1.2 rad each way.
    const [yaw, pitch] = await worst(fixture.cases.gimbal_pendulum!, 2);
    expect(yaw).toBeLessThan(4e-4);
    expect(pitch).toBeLessThan(2e-4);
  });

  it('swings a pendulum on a massless cart, its centre of mass falling straight down, as OpenSim does', async () => {
    // Measured: within 0.019 m and 0.038 rad over 2 s (the pendulum through 1.6 rad and back three times, the cart
    // 0.7 m). The floor adds m_f m / (m_f + m) (l cos q)^2 to the pendulum's turn, whose own inertia is small
    // here: 10% of it near the bottom at a floor of 1e-2 (0.25 rad off), 1% at 1e-3.
    const [rail, hinge] = await worst(fixture.cases.massless_cart!, 2);
    expect(rail).toBeLessThan(0.021);
    expect(hinge).toBeLessThan(0.042);
  });

  it("runs opensim-core's WalkerModel (a 3.0 file: a massless body between two sliders) onto its platform", async () => {
    // Measured: within 0.059 rad of OpenSim over the first 0.25 s (its feet on the platform's contact spheres);
    // from there the walker's contacts part it from OpenSim's (0.42 rad at 0.5 s), and at the fall's impact at
    // 0.70 s its light engine bodies (the floor's 0.7 g between the sliders, 50 g legs) turn past the divergence
    // check: see README "Any model".
    const errors = await worst(fixture.cases.walker!, 0.25);
    expect(Math.max(...errors)).toBeLessThan(0.065);
  });

  it('refuses a massless body at the end of a moving joint, as OpenSim does', () => {
    expect(fixture.leaf_message).toContain('massless but not internal and not welded to a massful body');
    const model = read('massless/gimbal_pendulum.osim');
    // The gimbal given the rod's mass, the rod none: a massless leaf.
    const leaf = {
      ...model,
      bodies: model.bodies.map((b) => ({ ...b, mass: b.name === 'rod' ? 0 : 1 })),
    };
    expect(() => describeMultibody(leaf)).toThrow(
      /body rod has no mass and moves \(joint pitch\), and it carries no body: its mass matrix is singular \(OpenSim 4\.6 refuses such a body too: "massless but not internal and not welded to a massful body"/,
    );
    // Both massless: the gimbal has no mass below it.
    const none = { ...leaf, bodies: leaf.bodies.map((b) => ({ ...b, mass: 0 })) };
    expect(() => describeMultibody(none)).toThrow(
      /body gimbal has no mass and moves \(joint yaw\), and no body below it has any/,
    );
  });
});
