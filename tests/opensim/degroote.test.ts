// The De Groote-Fregly 2016 muscle against OpenSim 4.6's DeGrooteFregly2016Muscle on gait2392 converted by
// DeGrooteFregly2016Muscle.replaceMuscles (tests/fixtures/opensim/degroote.json, scripts/reference/degroote.py):
// the converter against OpenSim's converted properties, then 300 states (explicit and implicit tendon dynamics).
import { describe, expect, it } from 'vitest';
import { deGrooteFromThelen, replaceMusclesWithDeGroote } from '../../src/model/muscle/degroote/convert.ts';
import { DeGrooteModel } from '../../src/model/muscle/degroote/model.ts';
import { createMuscleModelOutput } from '../../src/model/muscle/model.ts';
import type { DeGrooteMuscle } from '../../src/model/schema.ts';
import { loadRepoModel } from '../helpers/model.ts';
import { worstErrors } from '../helpers/worstErrors.ts';
import { deGrooteMuscleOf, deGrooteFixture as fixture } from './degrooteFixture.ts';

const thelen = loadRepoModel();

describe('DeGrooteFregly2016Muscle.replaceMuscles', () => {
  it('converts every gait2392 Thelen muscle to exactly the properties OpenSim 4.6 gives it', () => {
    const converted = replaceMusclesWithDeGroote(thelen);
    expect(converted.muscles.length).toBe(Object.keys(fixture.converted).length);
    for (const m of converted.muscles as DeGrooteMuscle[]) {
      const j = fixture.converted[m.name]!;
      expect(j.class).toBe('DeGrooteFregly2016Muscle');
      const { name, label, side, groups, path, ...props } = m;
      const { name: _n, label: _l, side: _s, groups: _g, path: _p, ...expected } = deGrooteMuscleOf(m.name);
      expect(props, m.name).toEqual(expected);
      expect(path).toBe(thelen.muscles.find((t) => t.name === name)!.path);
      expect(j.applies_force).toBe(true);
    }
  });

  it('keeps name, label, side, groups and path', () => {
    const t = thelen.muscles[0]!;
    const d = deGrooteFromThelen(t);
    expect([d.name, d.label, d.side, d.groups, d.path]).toEqual([t.name, t.label, t.side, t.groups, t.path]);
  });
});

describe('DeGrooteFregly2016Muscle against OpenSim 4.6', () => {
  it('the fixture is OpenSim 4.6, every muscle, every group', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
    expect(new Set(fixture.states.map((s) => s.muscle)).size).toBe(92);
    expect(new Set(fixture.groups)).toEqual(
      new Set(['equilibrium', 'uniform', 'slack_tendon', 'fast_lengthening', 'fast_shortening', 'implicit']),
    );
  });

  // The issue asks for 1% of the velocity scale and 0.5% of F_max; the same closed-form curves as OpenSim give
  // <= 2e-13 (velocity, relative: far from equilibrium the sinh makes velocities up to 1e267 v_max) and <= 1e-15
  // F_max (forces), so these bounds sit just above what is reached.
  it('every output, the state derivatives and the implicit residual match at every state', () => {
    const out = createMuscleModelOutput();
    const { worst, note: keep } = worstErrors();
    const note = (key: string, error: number, i: number) =>
      keep(key, error, `${i} ${fixture.states[i]!.muscle} ${fixture.groups[i]}`);
    fixture.states.forEach((s, i) => {
      const implicit = fixture.groups[i] === 'implicit';
      const m = new DeGrooteModel(deGrooteMuscleOf(s.muscle, implicit ? 'implicit' : 'explicit'));
      const p = m.params;
      const r = fixture.results[i]!;
      const fdot = s.normalized_tendon_force_derivative ?? 0;
      m.evaluateImplicit(s.activation, s.normalized_tendon_force, fdot, s.mtu_length, 0, out);
      const fiso = p.maxIsometricForce;
      // Far from equilibrium the forces in the fiber are as huge as the velocity (f_V from sinh is not).
      const scale = (x: number) => Math.max(fiso, Math.abs(x));
      note(
        'fiberVelocity',
        Math.abs(out.fiberVelocity - r.fiber_velocity!) /
          Math.max(p.maxFiberVelocity, Math.abs(r.fiber_velocity!)),
        i,
      );
      note('tendonForce', Math.abs(out.tendonForce - r.tendon_force!) / fiso, i);
      note(
        'activeFiberForce',
        Math.abs(out.activeFiberForce - r.active_fiber_force!) / scale(r.active_fiber_force!),
        i,
      );
      note(
        'passiveFiberForce',
        Math.abs(out.passiveFiberForce - r.passive_fiber_force!) / scale(r.passive_fiber_force!),
        i,
      );
      note(
        'passiveFiberElasticForce',
        Math.abs(out.passiveFiberElasticForce - r.passive_fiber_elastic_force!) / fiso,
        i,
      );
      note('pennationAngle', Math.abs(out.pennationAngle - r.pennation_angle!), i);
      note('fiberLength', Math.abs(out.fiberLength - r.fiber_length!) / p.optimalFiberLength, i);
      note('tendonLength', Math.abs(out.tendonLength - r.tendon_length!) / p.tendonSlackLength, i);
      note('activation', Math.abs(out.activation - r.activation_used!), i);
      note(
        'multipliers',
        Math.max(
          Math.abs(out.activeForceLength - r.active_force_length_multiplier!),
          Math.abs(out.passiveForceLength - r.passive_force_multiplier!),
          Math.abs(out.forceVelocity - r.force_velocity_multiplier!) /
            Math.max(1, Math.abs(r.force_velocity_multiplier!)),
        ),
        i,
      );
      note(
        'tendonStiffness',
        Math.abs(out.tendonStiffness - r.tendon_stiffness!) / (fiso / p.tendonSlackLength),
        i,
      );
      note(
        'activationDerivative',
        Math.abs(m.activationDerivative(s.activation, s.excitation) - r.activation_derivative!),
        i,
      );
      if (implicit) {
        const res = m.residual(s.activation, s.normalized_tendon_force, fdot, s.mtu_length, 0);
        note('residual', Math.abs(res - r.equilibrium_residual!), i);
      } else {
        const d = r.normalized_tendon_force_derivative!;
        note('tendonForceDerivative', Math.abs(out.fiberStateDerivative - d) / Math.max(1, Math.abs(d)), i);
      }
      if (s.equilibrium_normalized_tendon_force !== undefined) {
        note(
          'equilibrium',
          Math.abs(m.equilibrium(s.activation, s.mtu_length) - s.equilibrium_normalized_tendon_force),
          i,
        );
      }
    });
    const at = (k: string) => `${k}: ${worst[k]!.error} at ${worst[k]!.at}`;
    expect(worst.fiberVelocity!.error, at('fiberVelocity')).toBeLessThan(1e-12);
    expect(worst.tendonForce!.error, at('tendonForce')).toBe(0);
    expect(worst.activeFiberForce!.error, at('activeFiberForce')).toBeLessThan(1e-14);
    expect(worst.passiveFiberForce!.error, at('passiveFiberForce')).toBeLessThan(1e-14);
    expect(worst.passiveFiberElasticForce!.error, at('passiveFiberElasticForce')).toBeLessThan(1e-14);
    expect(worst.pennationAngle!.error, at('pennationAngle')).toBeLessThan(1e-15);
    expect(worst.fiberLength!.error, at('fiberLength')).toBeLessThan(1e-14);
    expect(worst.tendonLength!.error, at('tendonLength')).toBeLessThan(1e-14);
    expect(worst.activation!.error, at('activation')).toBe(0);
    expect(worst.multipliers!.error, at('multipliers')).toBeLessThan(1e-13);
    expect(worst.tendonStiffness!.error, at('tendonStiffness')).toBeLessThan(1e-13);
    expect(worst.activationDerivative!.error, at('activationDerivative')).toBeLessThan(1e-12);
    expect(worst.tendonForceDerivative!.error, at('tendonForceDerivative')).toBeLessThan(1e-12);
    expect(worst.residual!.error, at('residual')).toBeLessThan(1e-14);
    // OpenSim's bisection replayed midpoint by midpoint: the same f_T.
    expect(worst.equilibrium!.error, at('equilibrium')).toBeLessThan(1e-15);
  });
});
