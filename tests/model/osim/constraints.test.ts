import { describe, expect, it } from 'vitest';
import { readConstraints } from '../../../src/model/osim/constraints.ts';
import { lastSegment, readXml, type XmlNode } from '../../../src/model/osim/xml.ts';

// Sockets as parse.ts resolves them: a frame named "*_offset" stands 1 m along x on its body.
const frameOf = (n: XmlNode, socket: string) => {
  const target = lastSegment(n.children.find((c) => c.tag === socket)!.text);
  return target.endsWith('_offset')
    ? { body: target.slice(0, -7), frame: { translation: [1, 0, 0], orientation: [0, 0, 0.5] } }
    : { body: target, frame: { translation: [0, 0, 0], orientation: [0, 0, 0] } };
};
const read = (set: XmlNode | undefined) => readConstraints(set, frameOf as never);
const couplers = (set: XmlNode | undefined) => read(set).couplers;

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
    expect(couplers(set(COUPLER))).toEqual([
      {
        name: 'knee_beta',
        independent: 'knee_angle_r',
        dependent: 'knee_beta_r',
        function: { type: 'multiplier', scale: 2, function: { type: 'linear', coefficients: [0.5, 0.1] } },
        scaleFactor: 1.5,
      },
    ]);
    expect(couplers(set(COUPLER.replace('<scale_factor>1.5</scale_factor>', '')))[0]!.scaleFactor).toBe(1);
    expect(read(undefined)).toEqual({ couplers: [], bodyConstraints: [] });
  });

  it('reads past constraints that are not enforced, and refuses other enforced ones by name', () => {
    expect(couplers(set(COUPLER.replace('<isEnforced>true', '<isEnforced>false')))).toEqual([]);
    expect(
      read(set('<WeldConstraint name="w"><isEnforced>false</isEnforced></WeldConstraint>')).bodyConstraints,
    ).toEqual([]);
    expect(() =>
      read(
        set(
          '<RollingOnSurfaceConstraint name="r"><isEnforced>true</isEnforced></RollingOnSurfaceConstraint>',
        ),
      ),
    ).toThrow("RollingOnSurfaceConstraint 'r' is not supported");
    expect(() => read(set('<PointConstraint name="p"/>'))).toThrow(
      "PointConstraint 'p': missing <socket_body_1>",
    );
    expect(() =>
      read(set('<WeldConstraint><socket_frame1>/ground</socket_frame1></WeldConstraint>')),
    ).toThrow("WeldConstraint 'weldconstraint': missing <socket_frame2>");
  });

  it('reads a PointConstraint in its bodies (an offset socket keeps the point in the body) and a WeldConstraint on its frames', () => {
    const point = `<PointConstraint name="toe"><socket_body_1>/bodyset/toes</socket_body_1>
      <socket_body_2>ground_offset</socket_body_2><location_body_2>0.1 0 0.2</location_body_2></PointConstraint>`;
    const weld = `<WeldConstraint><socket_frame1>/bodyset/foot</socket_frame1>
      <socket_frame2>tibia_offset</socket_frame2></WeldConstraint>`;
    expect(read(set(point + weld)).bodyConstraints).toEqual([
      {
        kind: 'point',
        name: 'toe',
        body1: 'toes',
        point1: [0, 0, 0],
        body2: 'ground',
        point2: [0.1, 0, 0.2],
      },
      {
        kind: 'weld',
        name: 'weldconstraint',
        body1: 'foot',
        frame1: { translation: [0, 0, 0], orientation: [0, 0, 0] },
        body2: 'tibia',
        frame2: { translation: [1, 0, 0], orientation: [0, 0, 0.5] },
      },
    ]);
  });

  it('reads a PointOnLineConstraint in its bodies, and refuses a zero direction', () => {
    const line = (direction: string) => `<PointOnLineConstraint name="l">
      <socket_line_body>/ground</socket_line_body><line_direction_vec>${direction}</line_direction_vec>
      <point_on_line>0.1 0 0</point_on_line><socket_follower_body>block_offset</socket_follower_body>
      <point_on_follower>0 0.2 0</point_on_follower></PointOnLineConstraint>`;
    expect(read(set(line('0 2 0'))).bodyConstraints).toEqual([
      {
        kind: 'pointOnLine',
        name: 'l',
        body1: 'ground',
        point1: [0.1, 0, 0],
        direction: [0, 2, 0],
        body2: 'block',
        point2: [0, 0.2, 0],
      },
    ]);
    expect(() => read(set(line('0 0 0')))).toThrow("PointOnLineConstraint 'l': a zero line_direction_vec");
    expect(() => read(set(line('0 1 0').replace(/<point_on_line>.*<\/point_on_line>/, '')))).toThrow(
      'point_on_line',
    );
  });

  it('reads a ConstantDistanceConstraint in its bodies (the points default to the origins), and refuses a bad length', () => {
    const rod = (distance: string) => `<ConstantDistanceConstraint name="ligament">
      <socket_body_1>/bodyset/patella_offset</socket_body_1><socket_body_2>/bodyset/tibia</socket_body_2>
      <location_body_1>0.002 0.0015 0.0001</location_body_1>${distance}</ConstantDistanceConstraint>`;
    expect(read(set(rod('<constant_distance>0.0635</constant_distance>'))).bodyConstraints).toEqual([
      {
        kind: 'distance',
        name: 'ligament',
        body1: 'patella',
        point1: [0.002, 0.0015, 0.0001],
        body2: 'tibia',
        point2: [0, 0, 0],
        distance: 0.0635,
      },
    ]);
    expect(() => read(set(rod('')))).toThrow(
      "ConstantDistanceConstraint 'ligament': missing <constant_distance>",
    );
    expect(() => read(set(rod('<constant_distance>0</constant_distance>')))).toThrow(
      "ConstantDistanceConstraint 'ligament': constant_distance 0 is not a positive length",
    );
  });

  it('refuses a coupler of several independent coordinates', () => {
    const two = COUPLER.replace('>knee_angle_r<', '>knee_angle_r hip_flexion_r<');
    expect(() => read(set(two))).toThrow('of 2 independent coordinates is not supported');
  });
});
