import { describe, expect, it } from 'vitest';
import {
  FIBER_FORCE_LENGTH_DEFAULTS,
  FORCE_VELOCITY_DEFAULTS,
  fiberForceLengthCurve,
  fiberForceLengthInUse,
  forceVelocityCurve,
  forceVelocityInverseCurve,
  TENDON_FORCE_LENGTH_DEFAULTS,
  tendonForceLengthCurve,
  tendonForceLengthInUse,
} from '../../../../src/model/muscle/millard/curves.ts';

describe('Millard curves', () => {
  // Built from the same properties, the inverse curve is the forward curve's exact inverse (same control points,
  // x and y swapped). The muscle builds its inverse with other end slopes (half the near ones), which also moves
  // the near-v_max points, so there the two agree only near isometric.
  it('the inverse force-velocity curve inverts the forward one built from the same properties', () => {
    const props = { ...FORCE_VELOCITY_DEFAULTS, concentricSlopeAtVmax: 0.125, eccentricSlopeAtVmax: 0.075 };
    const fv = forceVelocityCurve(props);
    const inv = forceVelocityInverseCurve(props);
    for (let v = -1.2; v <= 1.2; v += 0.01) {
      expect(Math.abs(inv.value(fv.value(v)) - v)).toBeLessThan(1e-12);
    }
  });

  it('passes through its defining points: f_V(-1) = 0, f_V(0) = 1, f_V(1) = 1.4; f_SE(1 + 0.049) = 1', () => {
    const fv = forceVelocityCurve(FORCE_VELOCITY_DEFAULTS);
    expect(fv.value(-1)).toBe(0);
    expect(fv.value(0)).toBeCloseTo(1, 14);
    expect(fv.value(1)).toBeCloseTo(1.4, 13);
    // The tendon curve ends at the toe; beyond it is the line of slope kIso through (1 + e_iso, 1).
    expect(tendonForceLengthCurve(TENDON_FORCE_LENGTH_DEFAULTS).value(1.049)).toBeCloseTo(1, 12);
    expect(fiberForceLengthCurve(FIBER_FORCE_LENGTH_DEFAULTS).value(1.7)).toBeCloseTo(1, 12);
  });

  it('fits the optional properties as OpenSim when all are absent, and refuses some set', () => {
    expect(fiberForceLengthInUse(FIBER_FORCE_LENGTH_DEFAULTS)).toEqual({
      kLow: 0.2,
      kIso: 2 / 0.7,
      curviness: 0.75,
    });
    expect(tendonForceLengthInUse(TENDON_FORCE_LENGTH_DEFAULTS)).toEqual({
      kIso: 1.375 / 0.049,
      fToe: 2 / 3,
      curviness: 0.5,
    });
    expect(() => tendonForceLengthInUse({ strainAtOneNormForce: 0.049, curviness: 0.5 })).toThrow(
      /all set or all empty/,
    );
  });

  it('rejects properties OpenSim rejects', () => {
    expect(() =>
      forceVelocityCurve({ ...FORCE_VELOCITY_DEFAULTS, maxEccentricVelocityForceMultiplier: 1 }),
    ).toThrow(/exceed 1/);
    // The inverse needs finite end slopes.
    expect(() => forceVelocityInverseCurve(FORCE_VELOCITY_DEFAULTS)).toThrow(/concentric_slope_at_vmax/);
  });
});
