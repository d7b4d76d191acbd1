// The presets' defaults: 'seed' runs the seed report's section 4.1 muscle rules, 'opensim' OpenSim's
// Thelen2003Muscle without them; an explicit `rules` option wins, and the pose controller follows the simulation.
import { describe, expect, it } from 'vitest';
import { PoseController } from '../../src/control/poseController.ts';
import { OPENSIM_RULES, SIMULATION_RULES } from '../../src/model/muscle/rules.ts';
import { presetRules } from '../../src/model/preset.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

describe('presets', () => {
  const model = loadRepoModel();

  it('give each preset its muscle rules', () => {
    expect(presetRules('seed')).toBe(SIMULATION_RULES);
    expect(presetRules('opensim')).toBe(OPENSIM_RULES);
  });

  it('a simulation runs its preset rules unless told otherwise', async () => {
    const seed = await Simulation.create(model, { preset: 'seed' });
    const opensim = await Simulation.create(model, { preset: 'opensim' });
    const told = await Simulation.create(model, { preset: 'opensim', rules: SIMULATION_RULES });
    expect(seed.rules).toBe(SIMULATION_RULES);
    expect(opensim.rules).toBe(OPENSIM_RULES);
    expect(told.rules).toBe(SIMULATION_RULES);
    for (const s of [seed, opensim, told]) s.free();
  });

  it("'opensim' steps exactly as with OpenSim's rules given, and not as with section 4.1's", async () => {
    // Every muscle fully on: some section 4.1 rule acts within 100 steps (the third hash differs).
    const run = async (rules?: typeof OPENSIM_RULES) => {
      const sim = await Simulation.create(model, { preset: 'opensim', ...(rules ? { rules } : {}) });
      sim.setExcitations({}, 1);
      sim.step(100);
      const hash = sim.stateHash();
      sim.free();
      return hash;
    };
    const byDefault = await run();
    expect(byDefault).toBe(await run(OPENSIM_RULES));
    expect(byDefault).not.toBe(await run(SIMULATION_RULES));
  });

  it("the pose controller defaults to the simulation's rules", async () => {
    const sim = await Simulation.create(model, { preset: 'opensim' });
    const c = new PoseController(model, sim);
    // The rules are private to the controller: read them the way a test may.
    expect((c as unknown as { rules: unknown }).rules).toBe(OPENSIM_RULES);
    sim.free();
  });
});
