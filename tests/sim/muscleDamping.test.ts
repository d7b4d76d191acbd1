// The rigid tendons' force-velocity damping taken implicitly (src/sim/muscleDamping.ts), the welded foot carried
// by its talus (description.ts), against the same simulation at a twentieth of the step: the one-leg Rajagopal model's
// soleus alone at 0.5 turns the foot down at about its largest shortening speed.
import { describe, expect, it } from 'vitest';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { loadFixtureModel } from '../helpers/model.ts';

const PELVIS = ['pelvis_tilt', 'pelvis_list', 'pelvis_rotation', 'pelvis_tx', 'pelvis_ty', 'pelvis_tz'];

async function ankleAt20ms(dt: number, implicitDamping: boolean): Promise<number> {
  const sim = await ModelSimulation.create(loadFixtureModel('Rajagopal2015_right_leg_9musc'), {
    hold: PELVIS,
    excitations: { soleus_r: 0.5 },
    dt,
    implicitDamping,
  });
  sim.step(Math.round(0.02 / dt));
  const q = sim.coordinates()[sim.coordinateNames.indexOf('ankle_angle_r')]!;
  sim.free();
  return q;
}

describe('implicit muscle damping', () => {
  it('follows the converged motion at the 2 ms step, where the explicit step overshoots', async () => {
    // Measured: 0.1 ms -0.1883 rad (OpenSim -0.1883); 2 ms -0.1719, explicit -0.446 (-0.5752 with the foot held
    // to the talus by engine welds).
    const reference = await ankleAt20ms(0.0001, true);
    expect(Math.abs((await ankleAt20ms(0.002, true)) - reference)).toBeLessThan(0.02);
    expect(Math.abs((await ankleAt20ms(0.002, false)) - reference)).toBeGreaterThan(0.2);
  });

  it('changes nothing where no muscle has a rigid tendon', async () => {
    const model = loadFixtureModel('arm26');
    const run = async (implicitDamping: boolean) => {
      const sim = await ModelSimulation.create(model, { excitations: { BIClong: 0.4 }, implicitDamping });
      sim.step(100);
      const q = sim.coordinates();
      sim.free();
      return q;
    };
    expect(await run(true)).toEqual(await run(false));
  });
});
