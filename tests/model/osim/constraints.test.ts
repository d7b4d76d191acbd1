import { describe, expect, it } from 'vitest';
import { readConstraints } from '../../../src/model/osim/constraints.ts';
import { OsimError, readXml } from '../../../src/model/osim/xml.ts';

const set = (objects: string) =>
  readXml(`<ConstraintSet name="constraintset"><objects>${objects}</objects></ConstraintSet>`);

const COUPLER = `<CoordinateCouplerConstraint name="knee_beta">
  <isEnforced>true</isEnforced>
  <coupled_coordinates_function>
    <MultiplierFunction name="function"><function><LinearFunction name="function"><coefficients>0.5 0.1</coefficients></LinearFunction></function><scale>2</scale></MultiplierFunction>
  </coupled_coordinates_function>
  <independent_coordinate_names>knee_angle_r</independent_coordinate_names>
  <dependent_coordinate_name>knee_beta_r</dependent_coordinate_name>
  <scale_factor>1.5</scale_factor>
</CoordinateCouplerConstraint>`;

describe('readConstraints', () => {
  it('reads a CoordinateCouplerConstraint with its function and scale factor (1 when absent)', () => {
    expect(readConstraints(set(COUPLER))).toEqual([
      {
        name: 'knee_beta',
        independent: 'knee_angle_r',
        dependent: 'knee_beta_r',
        function: { type: 'multiplier', scale: 2, function: { type: 'linear', coefficients: [0.5, 0.1] } },
        scaleFactor: 1.5,
      },
    ]);
    expect(
      readConstraints(set(COUPLER.replace('<scale_factor>1.5</scale_factor>', '')))[0]!.scaleFactor,
    ).toBe(1);
    expect(readConstraints(undefined)).toEqual([]);
  });

  it('reads past constraints that are not enforced, and refuses other enforced ones by name', () => {
    expect(readConstraints(set(COUPLER.replace('<isEnforced>true', '<isEnforced>false')))).toEqual([]);
    expect(
      readConstraints(set('<WeldConstraint name="w"><isEnforced>false</isEnforced></WeldConstraint>')),
    ).toEqual([]);
    expect(() =>
      readConstraints(set('<WeldConstraint name="w"><isEnforced>true</isEnforced></WeldConstraint>')),
    ).toThrow("WeldConstraint 'w' is not supported");
    expect(() => readConstraints(set('<PointConstraint name="p"/>'))).toThrow(OsimError);
  });

  it('refuses a coupler of several independent coordinates', () => {
    const two = COUPLER.replace('>knee_angle_r<', '>knee_angle_r hip_flexion_r<');
    expect(() => readConstraints(set(two))).toThrow('of 2 independent coordinates is not supported');
  });
});
