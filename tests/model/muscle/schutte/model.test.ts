// The Schutte 1993 muscle's step (src/model/muscle/schutte/model.ts): its activation exact at a constant
// excitation, its fiber's backward-Euler step settling at OpenSim's static equilibrium, and the step stiffness the
// bodies are coupled through. Its agreement with OpenSim state by state is tests/opensim/schutte.test.ts.
import * as v from 'valibot';
import { describe, expect, it } from 'vitest';
import { createMuscleModelOutput } from '../../../../src/model/muscle/model.ts';
import { SchutteModel } from '../../../../src/model/muscle/schutte/model.ts';
import { type SchutteMuscle, SchutteMuscleSchema } from '../../../../src/model/schema.ts';
import { loadFixtureModel } from '../../../helpers/model.ts';

function muscle(model: string, name: string): SchutteMuscle {
  const m = loadFixtureModel(model).muscles.find((x) => x.name === name);
  if (m?.model !== 'Schutte1993Muscle_Deprecated') throw new Error(`${model}/${name}: no Schutte muscle`);
  return m;
}

// futureTaskSpace's BIClong (no pennation, the default curves) and DELT1 (22 deg), BothLegs' VASINT (the file's
// curves, pennated).
const CASES: readonly [string, string][] = [
  ['futureTaskSpace', 'BIClong'],
  ['futureTaskSpace', 'DELT1'],
  ['BothLegs', 'VASINT'],
];

describe('SchutteModel', () => {
  it.each(CASES)('%s/%s: the activation step is the exact solution of its law', (model, name) => {
    const m = new SchutteModel(muscle(model, name));
    const out = createMuscleModelOutput();
    const mtu = m.createState(0.3, 0).mtuLength;
    for (const [a0, u] of [
      [0.1, 0.9],
      [0.9, 0.05],
    ] as const) {
      // 1000 explicit Euler steps of da/dt against one step of 0.05 s.
      let a = a0;
      for (let i = 0; i < 100_000; i++) a += 5e-7 * m.activationDerivative(a, u);
      const s = { activation: a0, fiber: 0.1, mtuLength: mtu };
      m.step(s, u, mtu, 0.05, out);
      expect(Math.abs(s.activation - a)).toBeLessThan(1e-5);
    }
  });

  it.each(CASES)(
    '%s/%s: at constant MTU length the fiber settles at the static equilibrium',
    (model, name) => {
      const p = muscle(model, name);
      const m = new SchutteModel(p);
      const out = createMuscleModelOutput();
      const mtu = p.optimalFiberLength + p.tendonSlackLength * 1.01;
      const eq = m.equilibrium(0.6, mtu);
      // From 10% off the equilibrium, 8 ms steps at a steady activation.
      const s = { activation: 0.6, fiber: eq * 1.1, mtuLength: mtu };
      for (let i = 0; i < 500; i++) m.step(s, 0.6, mtu, 0.008, out);
      // computeIsometricForce stops once the forces agree within 0.01 N: its fiber is that close.
      const fiberForce = (out.activeFiberForce + out.passiveFiberForce) * Math.cos(out.pennationAngle);
      expect(Math.abs(fiberForce - out.tendonForce)).toBeLessThan(1e-6);
      expect(Math.abs(s.fiber - eq) / p.optimalFiberLength).toBeLessThan(1e-4);
      expect(Math.abs(out.fiberVelocity)).toBeLessThan(1e-6);
    },
  );

  it.each(CASES)(
    '%s/%s: the step stiffness is the step tendon force’s slope in MTU length',
    (model, name) => {
      const p = muscle(model, name);
      const m = new SchutteModel(p);
      const out = createMuscleModelOutput();
      const mtu = p.optimalFiberLength + p.tendonSlackLength * 1.02;
      // 3% off the equilibrium either way: at it (v = 0) the force-velocity relation changes branch, and the
      // slope with it (measured there: 0.206 against 0.191 MN/m on either side's mean).
      for (const off of [0.97, 1.03]) {
        const start = { activation: 0.5, fiber: m.equilibrium(0.5, mtu) * off, mtuLength: mtu };
        const forceAt = (l: number) => {
          const s = { ...start };
          m.step(s, 0.5, l, 0.008, out);
          return out.tendonForce;
        };
        const d = 1e-6;
        const slope = (forceAt(mtu + d) - forceAt(mtu - d)) / (2 * d);
        m.step({ ...start }, 0.5, mtu, 0.008, out);
        expect(out.stepStiffness).toBeGreaterThan(0);
        // The step takes one-sided differences of the velocity: worst 1.2e-3 (DELT1).
        expect(Math.abs(out.stepStiffness - slope) / slope).toBeLessThan(2e-3);
        // Less than the tendon's own: the fiber gives within the step.
        expect(out.stepStiffness).toBeLessThan(out.tendonStiffness);
      }
    },
  );

  it('takes a max_contraction_velocity of 0, which its equations do not use, as OpenSim 4.6 does', () => {
    // opensim-core's PushUpToesOnGroundWithMuscles.osim has such muscles; OpenSim loads and runs them.
    const p = muscle('futureTaskSpace', 'DELT1');
    const zero = v.parse(SchutteMuscleSchema, { ...p, maxContractionVelocity: 0 });
    expect(() => v.parse(SchutteMuscleSchema, { ...p, maxContractionVelocity: -1 })).toThrow();
    const [a, b] = [new SchutteModel(p), new SchutteModel(zero)];
    const [oa, ob] = [createMuscleModelOutput(), createMuscleModelOutput()];
    const mtu = p.optimalFiberLength + p.tendonSlackLength * 1.02;
    const start = { activation: 0.5, fiber: a.equilibrium(0.5, mtu) * 0.97, mtuLength: mtu };
    const [sa, sb] = [{ ...start }, { ...start }];
    a.step(sa, 0.7, mtu + 1e-3, 0.008, oa);
    b.step(sb, 0.7, mtu + 1e-3, 0.008, ob);
    expect(sb).toEqual(sa);
    expect(ob.tendonForce).toBe(oa.tendonForce);
    expect(ob.fiberVelocity).toBe(oa.fiberVelocity);
    expect(oa.normFiberVelocity).toBeCloseTo(
      oa.fiberVelocity / (p.maxContractionVelocity * p.optimalFiberLength),
      12,
    );
    expect(ob.normFiberVelocity).toBeNaN();
  });

  it('holds the tendon slack (no force) where the MTU is shorter than the fiber and slack length', () => {
    const p = muscle('futureTaskSpace', 'BIClong');
    const m = new SchutteModel(p);
    const mtu = p.tendonSlackLength + 0.5 * p.optimalFiberLength;
    expect(m.heldTendonForce(mtu, 0.6 * p.optimalFiberLength)).toBe(0);
    expect(m.heldTendonForce(mtu, 0.4 * p.optimalFiberLength)).toBeGreaterThan(0);
  });
});
