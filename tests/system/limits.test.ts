// Joint limits: the model's ranges for the legs (the knee's hinge limits in Rapier, the hip's ball-joint
// limit torques), anatomical ranges for the lumbar joint, reached by the strongest muscles pulling into them.
import { describe, expect, it } from 'vitest';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const DEG = Math.PI / 180;

async function settle(excitations: Record<string, number>, lockLumbar = false, steps = 750) {
  const sim = await Simulation.create(loadRepoModel(), { excitations, lockLumbar });
  let lo = Number.POSITIVE_INFINITY;
  let hi = Number.NEGATIVE_INFINITY;
  const track = (name: string) => {
    const q = sim.coordinate(name);
    lo = Math.min(lo, q);
    hi = Math.max(hi, q);
  };
  return {
    sim,
    lo: () => lo,
    hi: () => hi,
    run: (name: string) => {
      for (let s = 0; s < steps; s++) {
        sim.step(1);
        track(name);
      }
    },
  };
}

describe('joint limits', () => {
  it('stop the knee at full flexion (-120 deg) and at +10 deg extension', async () => {
    const flex = await settle({
      semimem_r: 1,
      semiten_r: 1,
      bifemlh_r: 1,
      bifemsh_r: 1,
      grac_r: 1,
      sar_r: 1,
      med_gas_r: 1,
    });
    flex.run('knee_angle_r');
    expect(flex.lo()).toBeGreaterThan(-120 * DEG - 0.5 * DEG);
    expect(flex.sim.coordinate('knee_angle_r')).toBeLessThan(-80 * DEG);
    flex.sim.free();
    const extend = await settle({ vas_med_r: 1, vas_int_r: 1, vas_lat_r: 1, rect_fem_r: 1 });
    extend.run('knee_angle_r');
    expect(extend.hi()).toBeLessThan(10 * DEG + 0.5 * DEG);
    expect(extend.sim.coordinate('knee_angle_r')).toBeGreaterThan(9 * DEG);
    extend.sim.free();
  });

  it('hold the lumbar joint against the back extensors at the anatomical 25 deg (in its 2 deg ramp)', async () => {
    const back = await settle({ ercspn_r: 1, ercspn_l: 1 });
    back.run('lumbar_extension');
    const limit = back.sim.spec.joints.find((j) => j.name === 'back')!.ranges[0]![1];
    expect(limit).toBeCloseTo(25 * DEG, 12);
    // CoordinateLimitForce-like: the stiffness ramps in over 2 deg past the bound, so it settles in the ramp.
    expect(back.hi()).toBeLessThan(limit + 2.5 * DEG);
    expect(back.sim.coordinate('lumbar_extension')).toBeGreaterThan(limit - 2 * DEG);
    back.sim.free();
  });

  it('keep the passive arms hanging near their rest pose in the fixed mode', async () => {
    const rest = await settle({}, true);
    rest.run('arm_flex_r');
    for (const c of ['arm_flex_r', 'arm_add_r', 'arm_rot_r', 'elbow_flex_l', 'neck_extension']) {
      expect(Math.abs(rest.sim.coordinate(c))).toBeLessThan(10 * DEG);
    }
    rest.sim.free();
  });
});
