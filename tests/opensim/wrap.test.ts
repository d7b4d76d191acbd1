// Wrapping against OpenSim 4.6 (tests/fixtures/opensim/wrap.json, scripts/reference/wrap.py): small models with
// one cylinder, sphere, ellipsoid or torus (quadrants, methods, ranges, two wraps), arm26's six muscles at 40
// random poses, Rajagopal 2016's 21 wrapped right-leg muscles at 8 and the thoracoscapular shoulder model's 27
// at 6 (cylinders, ellipsoids, spheres, seven paths over two wraps). The length, OpenSim's computeMomentArm (= the generalized force of its unit-tension point
// forces), getLengtheningSpeed and the tangent points agree to rounding.
import { describe, expect, it } from 'vitest';
import { FixturePath, loadWrapFixture, type WrapCase } from './wrapFixture.ts';

const fixture = loadWrapFixture();
const groups: WrapCase[] = [...fixture.cases, fixture.arm26, fixture.rajagopal, fixture.shoulder];

function worst(c: WrapCase, name: string) {
  const fp = new FixturePath(c, name);
  let length = 0;
  let momentArm = 0;
  let gap = 0;
  let speed = 0;
  let speedVsMomentArm = 0;
  let tangent = 0;
  let wrapped = 0;
  for (const s of c.samples) {
    const ref = s.paths[name]!;
    length = Math.max(length, Math.abs(fp.compute(s) - ref.length));
    const tp = ref.tangentPoints;
    const entries = Array.from(fp.path.current.subarray(0, fp.path.currentLength)).filter((e) => e < 0);
    expect(entries.length).toBe(tp.length);
    if (tp.length > 0) wrapped++;
    const at = new Float64Array(3);
    entries.forEach((e, k) => {
      fp.path.entryPosition(e, at);
      for (let i = 0; i < 3; i++) tangent = Math.max(tangent, Math.abs(at[i]! - (tp[k]![i + 1] as number)));
    });
    for (const q of c.coordinates) {
      const g = fp.generalizedForce(s, q);
      momentArm = Math.max(momentArm, Math.abs(g - ref.momentArm[q]!));
      gap = Math.max(gap, Math.abs(g + ref.dLdq[q]!));
      const v = fp.lengtheningSpeed(s, q);
      speed = Math.max(speed, Math.abs(v - ref.speed[q]!));
      speedVsMomentArm = Math.max(speedVsMomentArm, Math.abs(v + g));
    }
  }
  return { length, momentArm, gap, speed, speedVsMomentArm, tangent, wrapped };
}

describe('wrapping as OpenSim 4.6 computes it', () => {
  for (const c of groups)
    for (const name of Object.keys(c.paths))
      it(`${c.name}: ${name}`, () => {
        const w = worst(c, name);
        // measured worst: length 3.0e-15 m, moment arm 5.6e-15 m, speed 5.6e-15 m/s, tangent points 3.6e-15 m
        expect(w.length).toBeLessThan(1e-13);
        expect(w.momentArm).toBeLessThan(1e-13);
        expect(w.tangent).toBeLessThan(1e-13);
        expect(w.speed).toBeLessThan(1e-13);
        // with one wrap the lengthening speed is the power of the unit-tension forces (OpenSim's too); with
        // several, OpenSim's cached tangent positions turn its same-body segments and the two part (7 mm/rad on
        // TRIlong)
        if (c.paths[name]!.wraps.length <= 1) expect(w.speedVsMomentArm).toBeLessThan(1e-13);
        // BICshort has no wraps, the inactive cylinder is skipped, the swapped wraps never touch their path; the
        // shoulder's poses stay near its default, where 9 of its 27 paths do not reach their wrap objects
        const idle = ['BICshort', 'swapped wraps', 'cylinder inactive'].includes(
          c.name === 'arm26' ? name : c.name,
        );
        if (!idle && c.name !== 'shoulder') expect(w.wrapped).toBeGreaterThan(0);
      });

  it("the shoulder's paths wrap in 18 of 27, all seven over two wraps among them", () => {
    const c = fixture.shoulder;
    const names = Object.keys(c.paths).filter((n) => worst(c, n).wrapped > 0);
    expect(names.length).toBe(18);
    expect(names.filter((n) => c.paths[n]!.wraps.length === 2).length).toBe(7);
  });

  it('where OpenSim wraps exactly (sphere, torus, no wrap) the generalized force is -dL/dq', () => {
    // the central difference of OpenSim's length (step 1e-6): 1.6e-10 m at worst (BICshort)
    // (not the sphere's far side, whose arc OpenSim counts negative: there the forces pull against a length
    // that shrinks as the arc grows)
    const exact = [
      ...fixture.cases.filter((c) => /^(sphere|torus)/.test(c.name) && !/far side/.test(c.name)),
      fixture.arm26,
    ];
    for (const c of exact) {
      const name = c.name === 'arm26' ? 'BICshort' : 'path';
      expect(worst(c, name).gap).toBeLessThan(1e-9);
    }
  });

  it("elsewhere OpenSim's moment arm is not -dL/dq, and the generalized force is OpenSim's", () => {
    // measured gaps (m): TRIlong 1.34e-2, BIClong 1.27e-2, ellipsoid +x 3.8e-2, cylinder slider 8.9e-3
    const arm = fixture.arm26;
    expect(worst(arm, 'TRIlong').gap).toBeGreaterThan(0.01);
    expect(worst(arm, 'BIClong').gap).toBeGreaterThan(0.01);
  });
});
