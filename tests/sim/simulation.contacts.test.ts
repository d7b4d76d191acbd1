// The plant's contact read-out: where the ragdoll touches the ground and the normal force there. At rest on
// the ground the normal forces carry the whole weight; with the pelvis fixed there is no ground.
import { describe, expect, it } from 'vitest';
import { ContactSet } from '../../src/model/ragdoll/contacts.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

describe('Simulation.contacts', () => {
  const model = loadRepoModel();

  for (const preset of ['seed', 'opensim'] as const) {
    it(`${preset}: lying at rest after the fall, the ground's normal forces equal the weight`, async () => {
      const sim = await Simulation.create(model, { pelvis: 'free', preset });
      try {
        const contacts = new ContactSet(64);
        sim.step(1);
        // Standing at t = 0: the feet (and only the legs) touch.
        expect(sim.contacts(contacts)).toBeGreaterThan(0);
        const legs = new Set(['foot_r', 'foot_l', 'tibia_r', 'tibia_l']);
        for (let i = 0; i < contacts.count; i++)
          expect(legs.has(sim.bodyNames[contacts.body[i]!]!)).toBe(true);
        sim.step(2999);
        const weight = sim.spec.totalMass * sim.gravity;
        let mean = 0;
        for (let i = 0; i < 20; i++) {
          sim.step(1);
          expect(sim.contacts(contacts)).toBe(contacts.count);
          mean += contacts.totalNormalForce() / 20;
          for (let k = 0; k < contacts.count; k++) {
            expect(Math.abs(contacts.point[3 * k + 1]! - sim.groundHeight)).toBeLessThan(2e-3);
            // Rapier's contact data are single precision.
            expect(Math.abs(contacts.normal[3 * k + 1]! - 1)).toBeLessThan(1e-6);
            expect(contacts.normalForce[k]).toBeGreaterThanOrEqual(0);
          }
        }
        // Measured: within 1e-4 (seed) and 7e-4 (opensim: still settling) of the weight.
        expect(Math.abs(mean / weight - 1)).toBeLessThan(1.5e-3);
        const cop = contacts.centreOfPressure(new Float64Array(3));
        expect(cop[1]).toBeCloseTo(sim.groundHeight, 2);
        // A set too small holds what fits and says how many there were.
        const small = new ContactSet(1);
        expect(sim.contacts(small)).toBe(contacts.count);
        expect(small.count).toBe(1);
      } finally {
        sim.free();
      }
    });
  }

  it('reports none with the pelvis fixed (no ground)', async () => {
    const sim = await Simulation.create(model, { pelvis: 'fixed', excitations: { soleus_r: 1 } });
    try {
      sim.step(100);
      const contacts = new ContactSet(8);
      expect(sim.contacts(contacts)).toBe(0);
      expect(contacts.count).toBe(0);
      expect(Number.isNaN(contacts.centreOfPressure(new Float64Array(3))[0])).toBe(true);
    } finally {
      sim.free();
    }
  });
});
