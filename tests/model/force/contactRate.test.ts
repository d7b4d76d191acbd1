// The contacts' fastest rate (src/model/force/contactRate.ts) and the engine steps it asks for
// (src/sim/modelSimulation.ts contactSubstepsFor).
import { describe, expect, it } from 'vitest';
import { ContactRates } from '../../../src/model/force/contactRate.ts';

describe('ContactRates', () => {
  it("sums each body's contacts and gives the fastest body's max(sqrt(k/m), c/m), ground and massless left out", () => {
    const r = new ContactRates(Float64Array.from([2, 0.5, 0]));
    expect(r.rate).toBe(0);
    // Body 0 on ground: k 800 N/m twice (sqrt(1600 / 2) = 28.3), c 10 N s/m twice (20 / 2 = 10).
    r.note(0, -1, 800, 10);
    r.note(-1, 0, 800, 10);
    expect(r.rate).toBeCloseTo(Math.sqrt(800), 12);
    // Body 1 (0.5 kg) against body 2 (no mass: not counted): c 40 / 0.5 = 80.
    r.note(1, 2, 2, 40);
    expect(r.rate).toBe(80);
    r.reset();
    expect(r.rate).toBe(0);
  });
});
