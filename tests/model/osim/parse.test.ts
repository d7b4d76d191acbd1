import { describe, expect, it } from 'vitest';
import { ModelError, parseModel } from '../../../src/model/load.ts';
import { OsimError, parseOsim } from '../../../src/model/osim/parse.ts';
import { isCustomJoint } from '../../../src/model/schema.ts';

// A tiny OpenSim 4 model in gait2392's layout: ground -> pelvis -> tibia_r, one muscle with a fixed, a
// conditional and a moving point, one ObjectGroup. Comments and geometry as OpenSim writes them, to be skipped.
const OSIM = `<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="TinyModel">
    <Ground name="ground"><FrameGeometry name="frame_geometry"><socket_frame>..</socket_frame></FrameGeometry></Ground>
    <!--Acceleration due to gravity, expressed in ground.-->
    <gravity>0 -9.8066499999999994 0</gravity>
    <credits>Someone. License: http://creativecommons.org/licenses/by/3.0/ thanks</credits>
    <publications>A paper, 1990.</publications>
    <BodySet name="bodyset">
      <objects>
        <Body name="pelvis">
          <attached_geometry><Mesh name="pelvis_geom_1"><mesh_file>pelvis.vtp</mesh_file></Mesh></attached_geometry>
          <mass>11.776999999999999</mass>
          <mass_center>-0.070699999999999999 0 0</mass_center>
          <inertia>0.1028 0.087099999999999997 0.0579 0.001 -0.002 0.003</inertia>
        </Body>
        <Body name="tibia_r">
          <mass>3.7075</mass>
          <mass_center>0 -0.1867 0</mass_center>
          <inertia>0.0504 0.0051 0.0511 0 0 0</inertia>
        </Body>
      </objects>
      <groups />
    </BodySet>
    <JointSet name="jointset">
      <objects>
        <CustomJoint name="ground_pelvis">
          <socket_parent_frame>ground_offset</socket_parent_frame>
          <socket_child_frame>pelvis_offset</socket_child_frame>
          <coordinates>
            <Coordinate name="pelvis_tilt">
              <default_value>0.1</default_value>
              <range>-1.5707963300000001 1.5707963300000001</range>
              <clamped>true</clamped>
              <locked>false</locked>
            </Coordinate>
            <Coordinate name="pelvis_ty">
              <default_value>0.94999999999999996</default_value>
              <range>-1 2</range>
              <clamped>false</clamped>
              <locked>true</locked>
            </Coordinate>
          </coordinates>
          <frames>
            <PhysicalOffsetFrame name="ground_offset">
              <socket_parent>/ground</socket_parent>
              <translation>0 0 0</translation>
              <orientation>0 0 0</orientation>
            </PhysicalOffsetFrame>
            <PhysicalOffsetFrame name="pelvis_offset">
              <socket_parent>/bodyset/pelvis</socket_parent>
              <translation>0 0 0</translation>
              <orientation>0 0 0</orientation>
            </PhysicalOffsetFrame>
          </frames>
          <SpatialTransform>
            <TransformAxis name="rotation1"><coordinates>pelvis_tilt</coordinates><axis>0 0 1</axis>
              <LinearFunction name="function"><coefficients> 1 0</coefficients></LinearFunction></TransformAxis>
            <TransformAxis name="rotation2"><coordinates></coordinates><axis>1 0 0</axis>
              <Constant name="function"><value>0</value></Constant></TransformAxis>
            <TransformAxis name="rotation3"><coordinates></coordinates><axis>0 1 0</axis>
              <Constant name="function"><value>0</value></Constant></TransformAxis>
            <TransformAxis name="translation1"><coordinates></coordinates><axis>1 0 0</axis>
              <Constant name="function"><value>0</value></Constant></TransformAxis>
            <TransformAxis name="translation2"><coordinates>pelvis_ty</coordinates><axis>0 1 0</axis>
              <LinearFunction name="function"><coefficients> 1 0</coefficients></LinearFunction></TransformAxis>
            <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis>
              <Constant name="function"><value>0.25</value></Constant></TransformAxis>
          </SpatialTransform>
        </CustomJoint>
        <CustomJoint name="knee_r">
          <socket_parent_frame>pelvis_offset</socket_parent_frame>
          <socket_child_frame>tibia_r_offset</socket_child_frame>
          <coordinates>
            <Coordinate name="knee_angle_r">
              <default_value>0</default_value>
              <range>-2.0943950999999998 0.17453293</range>
              <clamped>false</clamped>
              <locked>false</locked>
            </Coordinate>
          </coordinates>
          <frames>
            <PhysicalOffsetFrame name="pelvis_offset">
              <socket_parent>/bodyset/pelvis</socket_parent>
              <translation>-0.0707 -0.0661 0.0835</translation>
              <orientation>0.1 0.2 -0.3</orientation>
            </PhysicalOffsetFrame>
            <PhysicalOffsetFrame name="tibia_r_offset">
              <socket_parent>/bodyset/tibia_r</socket_parent>
              <translation>0 0.01 0</translation>
              <orientation>0 0 0</orientation>
            </PhysicalOffsetFrame>
          </frames>
          <SpatialTransform>
            <TransformAxis name="rotation1"><coordinates>knee_angle_r</coordinates><axis>0 0 1</axis>
              <LinearFunction name="function"><coefficients> 1 0</coefficients></LinearFunction></TransformAxis>
            <TransformAxis name="rotation2"><coordinates></coordinates><axis>0 1 0</axis>
              <Constant name="function"><value>0</value></Constant></TransformAxis>
            <TransformAxis name="rotation3"><coordinates></coordinates><axis>1 0 0</axis>
              <Constant name="function"><value>0</value></Constant></TransformAxis>
            <TransformAxis name="translation1"><coordinates>knee_angle_r</coordinates><axis>1 0 0</axis>
              <SimmSpline name="function">
                <x> -2.0944 -1.74533 0.197344 2.0944</x>
                <y> -0.0032 0.00179 -0.005227 -0.00525</y>
              </SimmSpline></TransformAxis>
            <TransformAxis name="translation2"><coordinates></coordinates><axis>0 1 0</axis>
              <Constant name="function"><value>-0.4</value></Constant></TransformAxis>
            <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis>
              <Constant name="function"><value>0</value></Constant></TransformAxis>
          </SpatialTransform>
        </CustomJoint>
      </objects>
      <groups />
    </JointSet>
    <ForceSet name="forceset">
      <objects>
        <Thelen2003Muscle name="sar_r">
          <appliesForce>true</appliesForce>
          <GeometryPath name="geometrypath">
            <PathPointSet>
              <objects>
                <PathPoint name="sar_r-P1">
                  <!--Path to a Component that satisfies the Socket 'parent_frame'.-->
                  <socket_parent_frame>/bodyset/pelvis</socket_parent_frame>
                  <location>-0.0153 -0.0013 0.1242</location>
                </PathPoint>
                <ConditionalPathPoint name="sar_r-P2">
                  <socket_parent_frame>/bodyset/tibia_r</socket_parent_frame>
                  <location>-0.056 -0.0419 -0.0399</location>
                  <socket_coordinate>/jointset/knee_r/knee_angle_r</socket_coordinate>
                  <range>-2.0944 -0.7854</range>
                </ConditionalPathPoint>
                <MovingPathPoint name="sar_r-P3">
                  <socket_parent_frame>/bodyset/tibia_r</socket_parent_frame>
                  <socket_x_coordinate>/jointset/knee_r/knee_angle_r</socket_x_coordinate>
                  <socket_y_coordinate>/jointset/knee_r/knee_angle_r</socket_y_coordinate>
                  <socket_z_coordinate>/jointset/ground_pelvis/pelvis_tilt</socket_z_coordinate>
                  <x_location><SimmSpline><x> -2.0944 0 2.0944</x><y> 0.0082733 0.0554632 0.0648818</y></SimmSpline></x_location>
                  <y_location><LinearFunction><coefficients> 0.5 0.025</coefficients></LinearFunction></y_location>
                  <z_location><Constant><value>0.0018</value></Constant></z_location>
                </MovingPathPoint>
              </objects>
              <groups />
            </PathPointSet>
            <PathWrapSet><objects /><groups /></PathWrapSet>
          </GeometryPath>
          <optimal_force>1</optimal_force>
          <max_isometric_force>155.99999999999997</max_isometric_force>
          <optimal_fiber_length>0.52000000000000002</optimal_fiber_length>
          <tendon_slack_length>0.10000000000000001</tendon_slack_length>
          <pennation_angle_at_optimal>0</pennation_angle_at_optimal>
          <max_contraction_velocity>10</max_contraction_velocity>
          <FmaxTendonStrain>0.033000000000000002</FmaxTendonStrain>
          <FmaxMuscleStrain>0.59999999999999998</FmaxMuscleStrain>
          <KshapeActive>0.5</KshapeActive>
          <KshapePassive>4</KshapePassive>
          <Af>0.29999999999999999</Af>
          <Flen>1.8</Flen>
          <minimum_activation>0.02</minimum_activation>
          <activation_time_constant>0.01</activation_time_constant>
          <deactivation_time_constant>0.040000000000000001</deactivation_time_constant>
        </Thelen2003Muscle>
      </objects>
      <groups>
        <ObjectGroup name="R_knee_bend">
          <members> sar_r</members>
        </ObjectGroup>
      </groups>
    </ForceSet>
  </Model>
</OpenSimDocument>
`;

describe('parseOsim', () => {
  const model = parseOsim(OSIM, '/some/dir/tiny.osim');
  const customJoint = (i: number) => {
    const j = model.joints[i]!;
    if (!isCustomJoint(j)) throw new Error(`joint ${j.name} is a ${j.type}`);
    return j;
  };

  it('reads the header: source, credits, publications, license, gravity', () => {
    expect(model.format).toBe('musclepose-model');
    expect(model.version).toBe(1);
    expect(model.source).toEqual({ file: 'tiny.osim', modelName: 'TinyModel' });
    expect(model.credits).toBe('Someone. License: http://creativecommons.org/licenses/by/3.0/ thanks');
    expect(model.publications).toBe('A paper, 1990.');
    expect(model.license).toBe('CC BY 3.0 (http://creativecommons.org/licenses/by/3.0/)');
    // Number() of the file's text, never rounded: "-9.8066499999999994" is the double nearest -9.80665.
    expect(model.gravity).toEqual([0, Number('-9.8066499999999994'), 0]);
    expect(model.gravity[1]).toBe(-9.80665);
  });

  it('reads every body (ground excluded) with mass, centre of mass and the 6-vector inertia', () => {
    expect(model.bodies).toEqual([
      {
        name: 'pelvis',
        mass: 11.777,
        massCenter: [-0.0707, 0, 0],
        inertia: [0.1028, 0.0871, 0.0579, 0.001, -0.002, 0.003],
      },
      {
        name: 'tibia_r',
        mass: 3.7075,
        massCenter: [0, -0.1867, 0],
        inertia: [0.0504, 0.0051, 0.0511, 0, 0, 0],
      },
    ]);
  });

  it('resolves joint parent/child bodies through the PhysicalOffsetFrames and keeps the frames', () => {
    const [gp, knee] = model.joints;
    expect(gp!.parent).toBe('ground');
    expect(gp!.child).toBe('pelvis');
    expect(knee!.name).toBe('knee_r');
    expect(knee!.type).toBe('CustomJoint');
    expect(knee!.parent).toBe('pelvis');
    expect(knee!.child).toBe('tibia_r');
    expect(knee!.parentFrame).toEqual({
      translation: [-0.0707, -0.0661, 0.0835],
      orientation: [0.1, 0.2, -0.3],
    });
    expect(knee!.childFrame).toEqual({ translation: [0, 0.01, 0], orientation: [0, 0, 0] });
  });

  it('reads all six transform axes with their functions', () => {
    const knee = customJoint(1);
    expect(knee.spatialTransform.map((a) => a.name)).toEqual([
      'rotation1',
      'rotation2',
      'rotation3',
      'translation1',
      'translation2',
      'translation3',
    ]);
    expect(knee.spatialTransform[0]).toEqual({
      name: 'rotation1',
      axis: [0, 0, 1],
      coordinates: ['knee_angle_r'],
      function: { type: 'linear', coefficients: [1, 0] },
    });
    expect(knee.spatialTransform[2]).toEqual({
      name: 'rotation3',
      axis: [1, 0, 0],
      coordinates: [],
      function: { type: 'constant', value: 0 },
    });
    expect(knee.spatialTransform[3]).toEqual({
      name: 'translation1',
      axis: [1, 0, 0],
      coordinates: ['knee_angle_r'],
      function: {
        type: 'simmSpline',
        x: [-2.0944, -1.74533, 0.197344, 2.0944],
        y: [-0.0032, 0.00179, -0.005227, -0.00525],
      },
    });
    expect(knee.spatialTransform[4]!.function).toEqual({ type: 'constant', value: -0.4 });
    expect(customJoint(0).spatialTransform[5]!.function).toEqual({ type: 'constant', value: 0.25 });
  });

  it("gives a TransformAxis without a function OpenSim 4.6's default: linear of its one coordinate, else 0", () => {
    const knee =
      '<coordinates>knee_angle_r</coordinates><axis>0 0 1</axis>\n' +
      '              <LinearFunction name="function"><coefficients> 1 0</coefficients></LinearFunction>';
    const pelvisZ =
      '<axis>0 0 1</axis>\n              <Constant name="function"><value>0.25</value></Constant>';
    const xml = OSIM.replace(knee, '<coordinates>knee_angle_r</coordinates><axis>0 0 1</axis>').replace(
      pelvisZ,
      '<axis>0 0 1</axis>',
    );
    expect(xml.length).toBeLessThan(OSIM.length - 150);
    const bare = parseOsim(xml, 'x.osim');
    const [pelvis, kneeJoint] = [bare.joints[0]!, bare.joints[1]!];
    if (!isCustomJoint(pelvis) || !isCustomJoint(kneeJoint)) throw new Error('not CustomJoints');
    expect(kneeJoint.spatialTransform[0]!.function).toEqual({ type: 'linear', coefficients: [1, 0] });
    expect(pelvis.spatialTransform[5]!.function).toEqual({ type: 'constant', value: 0 });
    // Several coordinates need a function of several arguments: OpenSim throws too.
    const several = OSIM.replace(
      knee,
      '<coordinates>knee_angle_r pelvis_tilt</coordinates><axis>0 0 1</axis>',
    );
    expect(() => parseOsim(several, 'x.osim')).toThrow(
      /TransformAxis\[rotation1\]: TransformAxis of 2 coordinates \(knee_angle_r, pelvis_tilt\) and no function/,
    );
  });

  it('reads coordinates and infers the motion type from the axes that use them', () => {
    expect(model.coordinates).toEqual([
      {
        name: 'pelvis_tilt',
        joint: 'ground_pelvis',
        motionType: 'rotational',
        defaultValue: 0.1,
        range: [-1.57079633, 1.57079633],
        clamped: true,
        locked: false,
      },
      {
        name: 'pelvis_ty',
        joint: 'ground_pelvis',
        motionType: 'translational',
        defaultValue: 0.95,
        range: [-1, 2],
        clamped: false,
        locked: true,
      },
      {
        name: 'knee_angle_r',
        joint: 'knee_r',
        motionType: 'rotational',
        defaultValue: 0,
        range: [-2.0943951, 0.17453293],
        clamped: false,
        locked: false,
      },
    ]);
  });

  it('reads past a <motion_type>, as OpenSim 4 does (the joint decides)', () => {
    const xml = OSIM.replace(
      '<default_value>0.1</default_value>',
      '<motion_type>translational</motion_type><default_value>0.1</default_value>',
    );
    expect(parseOsim(xml, 'x.osim').coordinates[0]!.motionType).toBe(model.coordinates[0]!.motionType);
  });

  it('reads the muscle properties, with OpenSim 4.6 defaults for those the file leaves out', () => {
    const { path, ...props } = model.muscles[0]!;
    expect(props).toEqual({
      name: 'sar_r',
      label: 'Sartorius (R)',
      side: 'r',
      // Primary group from labels.ts first, then the model's ObjectGroup.
      groups: ['hip_flexor', 'knee_flexor'],
      maxIsometricForce: 155.99999999999997,
      optimalFiberLength: 0.52,
      tendonSlackLength: 0.1,
      pennationAngleAtOptimal: 0,
      maxContractionVelocity: 10,
      fmaxTendonStrain: 0.033,
      fmaxMuscleStrain: 0.6,
      kShapeActive: 0.5,
      kShapePassive: 4,
      af: 0.3,
      flen: 1.8,
      fvLinearExtrapThreshold: 0.95, // OpenSim 4.6 Thelen2003Muscle default
      maximumPennationAngle: 1.4706289056333368, // OpenSim 4.6 Thelen2003Muscle default (acos 0.1)
      minimumActivation: 0.02, // from the file
      activationTimeConstant: 0.01,
      deactivationTimeConstant: 0.04,
    });
    expect(Math.cos((props as { maximumPennationAngle: number }).maximumPennationAngle)).toBeCloseTo(0.1, 15);
  });

  it('reads fixed, conditional and moving path points in path order', () => {
    expect(model.muscles[0]!.path).toEqual([
      { type: 'fixed', name: 'sar_r-P1', body: 'pelvis', location: [-0.0153, -0.0013, 0.1242] },
      {
        type: 'conditional',
        name: 'sar_r-P2',
        body: 'tibia_r',
        location: [-0.056, -0.0419, -0.0399],
        coordinate: 'knee_angle_r',
        range: [-2.0944, -0.7854],
      },
      {
        type: 'moving',
        name: 'sar_r-P3',
        body: 'tibia_r',
        x: {
          coordinate: 'knee_angle_r',
          function: { type: 'simmSpline', x: [-2.0944, 0, 2.0944], y: [0.0082733, 0.0554632, 0.0648818] },
        },
        y: { coordinate: 'knee_angle_r', function: { type: 'linear', coefficients: [0.5, 0.025] } },
        z: { coordinate: 'pelvis_tilt', function: { type: 'constant', value: 0.0018 } },
      },
    ]);
  });

  it('reads past ObjectGroups that are not gait2392 muscle groups', () => {
    const xml = OSIM.replace('R_knee_bend', 'R_knee_wobble');
    expect(parseOsim(xml, 'x.osim').muscles[0]!.groups).toEqual(['hip_flexor']);
  });

  it('keeps the name of a muscle gait2392 does not have as its label, its side from an _r/_l suffix', () => {
    const m = parseOsim(
      OSIM.replace('<Thelen2003Muscle name="sar_r">', '<Thelen2003Muscle name="BIClong">'),
      'x.osim',
    );
    expect(m.muscles[0]).toMatchObject({ name: 'BIClong', label: 'BIClong', groups: [] });
    expect(m.muscles[0]!.side).toBeUndefined();
  });

  it('gives a muscle in no ObjectGroup its primary group only', () => {
    const xml = OSIM.replace('<members> sar_r</members>', '<members></members>');
    expect(parseOsim(xml, 'x.osim').muscles[0]!.groups).toEqual(['hip_flexor']);
  });

  it('makes a model that parseModel accepts unchanged', () => {
    expect(parseModel(JSON.parse(JSON.stringify(model)))).toEqual(model);
  });

  it('validates what it read: a bad value in the file is a ModelError naming the muscle', () => {
    const xml = OSIM.replace(
      '<optimal_fiber_length>0.52000000000000002</optimal_fiber_length>',
      '<optimal_fiber_length>-0.5</optimal_fiber_length>',
    );
    expect(() => parseOsim(xml, 'x.osim')).toThrow(ModelError);
    expect(() => parseOsim(xml, 'x.osim')).toThrow(
      'muscles[0] (sar_r).optimalFiberLength: Invalid value: Expected >0',
    );
    const unknownBody = OSIM.replace(
      '<socket_parent_frame>/bodyset/pelvis</socket_parent_frame>',
      '<socket_parent_frame>/bodyset/femur_r</socket_parent_frame>',
    );
    expect(() => parseOsim(unknownBody, 'x.osim')).toThrow('(sar_r-P1).body: unknown body "femur_r"');
  });

  it('names the element when the file lacks something or has what it does not support', () => {
    const cases: [string, string, RegExp][] = [
      [
        '<max_isometric_force>155.99999999999997</max_isometric_force>',
        '',
        /Thelen2003Muscle\[sar_r\]: missing <max_isometric_force>/,
      ],
      [
        '<Constant><value>0.0018</value></Constant>',
        '<StepFunction/>',
        /MovingPathPoint\[sar_r-P3\]\/z_location\/StepFunction: function <StepFunction> is not supported/,
      ],
      [
        '<Constant><value>0.0018</value></Constant>',
        '<Bogus/>',
        /MovingPathPoint\[sar_r-P3\]\/z_location: expected a function \(Constant, LinearFunction, SimmSpline, PiecewiseLinearFunction, PolynomialFunction, MultiplierFunction\)/,
      ],
      ['<mass>3.7075</mass>', '<mass>heavy</mass>', /Body\[tibia_r\]\/mass: "heavy" is not a number/],
      [
        '</objects>\n      <groups>',
        '<ExpressionBasedCoordinateForce name="x"/></objects>\n      <groups>',
        /ExpressionBasedCoordinateForce 'x' is not supported/,
      ],
    ];
    for (const [from, to, message] of cases) {
      const xml = OSIM.replace(from, to);
      expect(xml).not.toBe(OSIM);
      expect(() => parseOsim(xml, 'x.osim')).toThrow(OsimError);
      expect(() => parseOsim(xml, 'x.osim')).toThrow(message);
    }
  });

  it('reads a PinJoint with its coordinate; refuses unknown joints, and malformed XML, with an OsimError', () => {
    const as = (tag: string) =>
      OSIM.replace('<CustomJoint name="knee_r">', `<${tag} name="knee_r">`).replace(
        '</CustomJoint>\n      </objects>',
        `</${tag}>\n      </objects>`,
      );
    const pin = parseOsim(as('PinJoint'), 'x.osim').joints[1]!;
    expect(pin).toMatchObject({
      type: 'PinJoint',
      parent: 'pelvis',
      child: 'tibia_r',
      coordinates: ['knee_angle_r'],
    });
    expect(() => parseOsim(as('ConstantCurvatureJoint'), 'x.osim')).toThrow(
      /ConstantCurvatureJoint\[knee_r\]: ConstantCurvatureJoint 'knee_r' is not supported/,
    );
    expect(() => parseOsim(as('EllipsoidJoint'), 'x.osim')).toThrow(
      /EllipsoidJoint\[knee_r\]: a EllipsoidJoint has 3 coordinates, the file lists 1/,
    );
    expect(() => parseOsim(as('BallJoint'), 'x.osim')).toThrow(
      /a BallJoint has 3 coordinates, the file lists 1/,
    );
    expect(() => parseOsim(OSIM.replace('</BodySet>', '</BodySett>'), 'x.osim')).toThrow(OsimError);
  });

  it("reads an EllipsoidJoint's and a ScapulothoracicJoint's ellipsoid, refusing one without it", () => {
    const coordinate = (n: string) =>
      `<Coordinate name="${n}"><default_value>0</default_value><range>-1 1</range></Coordinate>`;
    const model = (joint: string) => `<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="m"><ground name="ground" /><gravity>0 -9.80665 0</gravity>
  <BodySet><objects><Body name="b"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>0.01 0.01 0.01 0 0 0</inertia></Body></objects></BodySet>
  <JointSet><objects>${joint}</objects></JointSet></Model></OpenSimDocument>`;
    const sockets =
      '<socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/b</socket_child_frame>';
    const ellipsoid = (extra: string) =>
      model(
        `<EllipsoidJoint name="e">${sockets}<coordinates>${['x', 'y', 'z'].map(coordinate).join('')}</coordinates>${extra}</EllipsoidJoint>`,
      );
    expect(parseOsim(ellipsoid('<radii_x_y_z>0.1 0.2 0.3</radii_x_y_z>'), 'e.osim').joints[0]).toMatchObject({
      type: 'EllipsoidJoint',
      coordinates: ['x', 'y', 'z'],
      radii: [0.1, 0.2, 0.3],
    });
    expect(() => parseOsim(ellipsoid(''), 'e.osim')).toThrow(
      /EllipsoidJoint\[e\]: EllipsoidJoint 'e' has no <radii_x_y_z>/,
    );
    const scapula = (extra: string) =>
      model(
        `<ScapulothoracicJoint name="s">${sockets}<coordinates>${['a', 'e', 'u', 'w'].map(coordinate).join('')}</coordinates>${extra}</ScapulothoracicJoint>`,
      );
    // OpenSim's defaults where the winging axis is not given: through the origin along y.
    expect(
      parseOsim(
        scapula('<thoracic_ellipsoid_radii_x_y_z>0.08 0.2 0.09</thoracic_ellipsoid_radii_x_y_z>'),
        's.osim',
      ).joints[0],
    ).toMatchObject({
      type: 'ScapulothoracicJoint',
      radii: [0.08, 0.2, 0.09],
      wingingOrigin: [0, 0],
      wingingDirection: 0,
    });
    expect(() =>
      parseOsim(
        scapula('<thoracic_ellipsoid_radii_x_y_z>0.1 0 0.1</thoracic_ellipsoid_radii_x_y_z>'),
        's.osim',
      ),
    ).toThrow(/thoracic_ellipsoid_radii_x_y_z: the ellipsoid's radii must be positive, got 0.1 0 0.1/);
  });
});
