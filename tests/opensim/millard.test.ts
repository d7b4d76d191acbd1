// The Millard 2012 muscle against OpenSim 4.6's Millard2012EquilibriumMuscle on gait2392_millard2012muscle.osim
// (tests/fixtures/opensim/millard.json, written by scripts/reference/millard.py): 300 states over all 92 muscles,
// near equilibrium, uniform, slack tendon, fast lengthening and fast shortening; the curves; the equilibrium.
import { describe, expect, it } from 'vitest';
import { MillardModel } from '../../src/model/muscle/millard/model.ts';
import { createMuscleModelOutput } from '../../src/model/muscle/model.ts';
import { type Worst, worstErrors } from '../helpers/worstErrors.ts';
import { millardFixture as fixture, millardMuscleOf } from './millardFixture.ts';

const models = new Map<string, MillardModel>();
function modelOf(name: string): MillardModel {
  let m = models.get(name);
  if (!m) {
    m = new MillardModel(millardMuscleOf(name));
    models.set(name, m);
  }
  return m;
}

/** Worst error per output over all states: each force relative to F_max, velocity to max(v_max L_opt, |v|). */
function compare(): Record<string, Worst> {
  const { worst, note: keep } = worstErrors();
  const note = (key: string, error: number, i: number) =>
    keep(key, error, `${i} ${fixture.states[i]!.muscle} ${fixture.groups[i]}`);
  const out = createMuscleModelOutput();
  fixture.states.forEach((s, i) => {
    const m = modelOf(s.muscle);
    const p = m.params;
    const r = fixture.results[i]!;
    m.evaluate(s.activation, s.fiber_length, s.mtu_length, 0, out);
    const fiso = p.maxIsometricForce;
    note(
      'fiberVelocity',
      Math.abs(out.fiberVelocity - r.fiber_velocity!) /
        Math.max(p.maxFiberVelocity, Math.abs(r.fiber_velocity!)),
      i,
    );
    note('tendonForce', Math.abs(out.tendonForce - r.tendon_force!) / fiso, i);
    note('activeFiberForce', Math.abs(out.activeFiberForce - r.active_fiber_force!) / fiso, i);
    note('passiveFiberForce', Math.abs(out.passiveFiberForce - r.passive_fiber_force!) / fiso, i);
    note(
      'passiveFiberElasticForce',
      Math.abs(out.passiveFiberElasticForce - r.passive_fiber_elastic_force!) / fiso,
      i,
    );
    note(
      'passiveFiberDampingForce',
      Math.abs(out.passiveFiberDampingForce - r.passive_fiber_damping_force!) / fiso,
      i,
    );
    note('pennationAngle', Math.abs(out.pennationAngle - r.pennation_angle!), i);
    note('tendonLength', Math.abs(out.tendonLength - r.tendon_length!) / p.tendonSlackLength, i);
    note('fiberLength', Math.abs(out.fiberLength - r.fiber_length_used!) / p.optimalFiberLength, i);
    note('activation', Math.abs(out.activation - r.activation_used!), i);
    note(
      'multipliers',
      Math.max(
        Math.abs(out.activeForceLength - r.active_force_length_multiplier!),
        Math.abs(out.passiveForceLength - r.passive_force_multiplier!),
        Math.abs(out.forceVelocity - r.force_velocity_multiplier!),
      ),
      i,
    );
    note(
      'tendonStiffness',
      Math.abs(out.tendonStiffness - r.tendon_stiffness!) / (fiso / p.tendonSlackLength),
      i,
    );
    if (s.equilibrium_fiber_length !== undefined) {
      const l = m.equilibrium(s.activation, s.mtu_length);
      note('equilibrium', Math.abs(l - s.equilibrium_fiber_length) / p.optimalFiberLength, i);
    }
  });
  return worst;
}

describe('Millard2012EquilibriumMuscle against OpenSim 4.6', () => {
  it('the fixture is OpenSim 4.6, every muscle, every group, both tendon states', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
    expect(new Set(fixture.states.map((s) => s.muscle)).size).toBe(92);
    expect(new Set(fixture.groups)).toEqual(
      new Set(['equilibrium', 'uniform', 'slack_tendon', 'fast_lengthening', 'fast_shortening']),
    );
    const slack = fixture.results.filter(
      (r, i) => r.tendon_length! < modelOf(fixture.states[i]!.muscle).params.tendonSlackLength,
    );
    expect(slack.length).toBeGreaterThan(50);
    const v = fixture.results.map((r) => r.normalized_fiber_velocity!);
    expect(Math.min(...v)).toBeLessThan(-1);
    expect(Math.max(...v)).toBeGreaterThan(1);
  });

  // The issue asks for 1% of the velocity scale and 0.5% of F_max; the model is OpenSim's own algorithm (its Newton
  // iteration replayed step by step), measured at <= 7e-13 (velocity) and 4e-11 F_max (the damping force of a fiber
  // lengthening at 1000 v_max), so these bounds sit just above what is reached.
  it('every output matches at every state', () => {
    const w = compare();
    const at = (k: string) => `${k}: ${w[k]!.error} at ${w[k]!.at}`;
    expect(w.fiberVelocity!.error, at('fiberVelocity')).toBeLessThan(1e-11);
    expect(w.tendonForce!.error, at('tendonForce')).toBeLessThan(1e-11);
    expect(w.activeFiberForce!.error, at('activeFiberForce')).toBeLessThan(1e-11);
    expect(w.passiveFiberForce!.error, at('passiveFiberForce')).toBeLessThan(1e-9);
    expect(w.passiveFiberElasticForce!.error, at('passiveFiberElasticForce')).toBeLessThan(1e-12);
    expect(w.passiveFiberDampingForce!.error, at('passiveFiberDampingForce')).toBeLessThan(1e-9);
    expect(w.pennationAngle!.error, at('pennationAngle')).toBeLessThan(1e-14);
    expect(w.tendonLength!.error, at('tendonLength')).toBeLessThan(1e-14);
    expect(w.fiberLength!.error, at('fiberLength')).toBeLessThan(1e-14);
    expect(w.activation!.error, at('activation')).toBe(0);
    expect(w.multipliers!.error, at('multipliers')).toBeLessThan(1e-11);
    expect(w.tendonStiffness!.error, at('tendonStiffness')).toBeLessThan(1e-10);
  });

  it("the static equilibrium fiber length is OpenSim equilibrateMuscles' to 1e-12 L_opt", () => {
    const w = compare();
    expect(fixture.states.filter((s) => s.equilibrium_fiber_length !== undefined).length).toBe(60);
    expect(w.equilibrium!.error, w.equilibrium!.at).toBeLessThan(1e-12);
  });

  it("the curves match OpenSim's at 61 points each, value and slope (the inverse force-velocity curve too)", () => {
    const p = modelOf(fixture.curves.muscle).params;
    const curves = {
      active_force_length: p.activeForceLength,
      force_velocity: p.forceVelocity,
      force_velocity_inverse: p.forceVelocityInverse,
      fiber_force_length: p.fiberForceLength,
      tendon_force_length: p.tendonForceLength,
    };
    for (const [key, curve] of Object.entries(curves)) {
      const s = fixture.curves[key]!;
      s.x.forEach((x, i) => {
        curve.evaluate(x);
        const y = curve.y;
        expect(Math.abs(y - s.value[i]!), `${key}(${x})`).toBeLessThan(1e-12);
        expect(
          Math.abs(curve.slope - s.slope[i]!) / Math.max(1, Math.abs(s.slope[i]!)),
          `${key}'(${x})`,
        ).toBeLessThan(1e-11);
      });
    }
  });

  it("the properties in use are OpenSim's after finalizeFromProperties (damping, minimum fiber length, fits)", () => {
    for (const [name, q] of Object.entries(fixture.muscle_properties)) {
      const p = modelOf(name).params;
      expect(p.fiberDamping).toBe(q.fiber_damping);
      expect(p.minimumActivation).toBe(q.minimum_activation);
      expect(p.minimumFiberLength).toBeCloseTo(q.minimum_fiber_length!, 15);
      expect(p.minimumFiberLengthAlongTendon).toBeCloseTo(q.minimum_fiber_length_along_tendon!, 15);
    }
  });
});
