// The .osim reader on the muscle classes beside Thelen's (Millard, De Groote, Schutte, RigidTendonMuscle): the properties a file sets, OpenSim 4.6's defaults for the
// rest, and errors that name the muscle and the property.
import { describe, expect, it } from 'vitest';
import { createMuscleModel } from '../../../src/model/muscle/model.ts';
import { OsimError, parseOsim } from '../../../src/model/osim/parse.ts';
import { isThelenModel } from '../../../src/model/schema.ts';

const axis = (name: string, body: string) =>
  `<TransformAxis name="${name}"><coordinates>${body}</coordinates><axis>0 0 1</axis>` +
  (body
    ? '<LinearFunction><coefficients>1 0</coefficients></LinearFunction>'
    : '<Constant><value>0</value></Constant>') +
  '</TransformAxis>';
const path = (m: string) => `<GeometryPath><PathPointSet><objects>
  <PathPoint name="${m}-P1"><socket_parent_frame>/bodyset/pelvis</socket_parent_frame><location>0 0 0</location></PathPoint>
  <PathPoint name="${m}-P2"><socket_parent_frame>/bodyset/pelvis</socket_parent_frame><location>0 -0.3 0</location></PathPoint>
  </objects></PathPointSet></GeometryPath>`;
const model = (muscles: string) => `<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="Tiny">
  <gravity>0 -9.80665 0</gravity><credits>x</credits>
  <BodySet><objects><Body name="pelvis"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet>
  <JointSet><objects><CustomJoint name="ground_pelvis">
    <socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>pelvis_offset</socket_child_frame>
    <coordinates><Coordinate name="pelvis_tilt"><default_value>0</default_value><range>-1 1</range><clamped>false</clamped><locked>false</locked></Coordinate></coordinates>
    <frames><PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
      <PhysicalOffsetFrame name="pelvis_offset"><socket_parent>/bodyset/pelvis</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames>
    <SpatialTransform>${axis('rotation1', 'pelvis_tilt')}${axis('rotation2', '')}${axis('rotation3', '')}${axis('translation1', '')}${axis('translation2', '')}${axis('translation3', '')}</SpatialTransform>
  </CustomJoint></objects></JointSet>
  <ForceSet><objects>${muscles}</objects></ForceSet>
</Model></OpenSimDocument>`;

const MILLARD = `<Millard2012EquilibriumMuscle name="sar_r">${path('sar_r')}
  <max_isometric_force>156</max_isometric_force><optimal_fiber_length>0.52</optimal_fiber_length>
  <tendon_slack_length>0.1</tendon_slack_length><fiber_damping>0.05</fiber_damping>
  <ActiveForceLengthCurve><minimum_value>0</minimum_value></ActiveForceLengthCurve>
  <TendonForceLengthCurve><strain_at_one_norm_force>0.04</strain_at_one_norm_force><stiffness_at_one_norm_force>40</stiffness_at_one_norm_force>
    <norm_force_at_toe_end>0.5</norm_force_at_toe_end><curviness>0.4</curviness></TendonForceLengthCurve>
</Millard2012EquilibriumMuscle>`;
const DEGROOTE = `<DeGrooteFregly2016Muscle name="grac_r">${path('grac_r')}
  <max_isometric_force>108</max_isometric_force><optimal_fiber_length>0.352</optimal_fiber_length>
  <tendon_slack_length>0.14</tendon_slack_length><pennation_angle_at_optimal>0.05</pennation_angle_at_optimal>
  <tendon_compliance_dynamics_mode>implicit</tendon_compliance_dynamics_mode><min_control>-Inf</min_control>
</DeGrooteFregly2016Muscle>`;

describe('reading Millard2012EquilibriumMuscle and DeGrooteFregly2016Muscle', () => {
  const m = parseOsim(model(MILLARD + DEGROOTE), 'tiny.osim');

  it('reads what the file sets and takes OpenSim 4.6 defaults for the rest', () => {
    expect(isThelenModel(m)).toBe(false);
    const [millard, degroote] = m.muscles;
    expect(millard).toMatchObject({
      model: 'Millard2012EquilibriumMuscle',
      maxIsometricForce: 156,
      pennationAngleAtOptimal: 0,
      maxContractionVelocity: 10,
      fiberDamping: 0.05,
      minimumActivation: 0.01,
      activationTimeConstant: 0.01,
      deactivationTimeConstant: 0.04,
      activeForceLengthCurve: { minimumValue: 0, maxNormActiveFiberLength: 1.8123 },
      forceVelocityCurve: { isometricSlope: 5, maxEccentricVelocityForceMultiplier: 1.4 },
      fiberForceLengthCurve: { strainAtZeroForce: 0, strainAtOneNormForce: 0.7 },
      tendonForceLengthCurve: {
        strainAtOneNormForce: 0.04,
        stiffnessAtOneNormForce: 40,
        normForceAtToeEnd: 0.5,
        curviness: 0.4,
      },
    });
    expect(millard).not.toHaveProperty('fiberForceLengthCurve.curviness');
    expect(degroote).toMatchObject({
      model: 'DeGrooteFregly2016Muscle',
      activationTimeConstant: 0.015,
      deactivationTimeConstant: 0.06,
      tendonStrainAtOneNormForce: 0.049,
      passiveFiberStrainAtOneNormForce: 0.6,
      activationDynamicsSmoothing: 0.1,
      tendonComplianceDynamicsMode: 'implicit',
      maxControl: 1,
    });
    expect(degroote).not.toHaveProperty('minControl');
    // Both build into working models.
    for (const x of m.muscles) expect(createMuscleModel(x).equilibrium(0.5, 0.62)).toBeGreaterThan(0);
  });

  it('reads Schutte1993Muscle (as Schutte1993Muscle_Deprecated) with its curves, and the defaults without them', () => {
    const given = `<Schutte1993Muscle name="vas_r">${path('vas_r')}
      <min_control>0.02</min_control><max_isometric_force>1000</max_isometric_force>
      <optimal_fiber_length>0.09</optimal_fiber_length><tendon_slack_length>0.2</tendon_slack_length>
      <pennation_angle_at_optimal>0.05</pennation_angle_at_optimal><time_scale>0.2</time_scale>
      <activation1>7</activation1><activation2>1.5</activation2><damping>0.05</damping>
      <tendon_force_length_curve><SimmSpline><x>0 0.01 0.02</x><y>0 0.1 0.3</y></SimmSpline></tendon_force_length_curve>
      <active_force_length_curve><SimmSpline><x>0.5 1 1.5</x><y>0 1 0</y></SimmSpline></active_force_length_curve>
      <passive_force_length_curve><SimmSpline><x>1 1.5 2</x><y>0 1 2</y></SimmSpline></passive_force_length_curve>
    </Schutte1993Muscle>`;
    const silent = `<Schutte1993Muscle_Deprecated name="rf_r">${path('rf_r')}
      <max_isometric_force>800</max_isometric_force><optimal_fiber_length>0.1</optimal_fiber_length>
      <tendon_slack_length>0.3</tendon_slack_length></Schutte1993Muscle_Deprecated>`;
    const m = parseOsim(model(given + silent), 'x.osim');
    expect(isThelenModel(m)).toBe(false);
    const [vas, rf] = m.muscles;
    expect(vas).toMatchObject({
      model: 'Schutte1993Muscle_Deprecated',
      timeScale: 0.2,
      activation1: 7,
      activation2: 1.5,
      damping: 0.05,
      pennationAngleAtOptimal: 0.05,
      minControl: 0.02,
      maxControl: 1,
      tendonForceLengthCurve: { type: 'simmSpline', x: [0, 0.01, 0.02], y: [0, 0.1, 0.3] },
      activeForceLengthCurve: { type: 'simmSpline', x: [0.5, 1, 1.5], y: [0, 1, 0] },
      passiveForceLengthCurve: { type: 'simmSpline', x: [1, 1.5, 2], y: [0, 1, 2] },
    });
    // Schutte1993Muscle_Deprecated::constructProperties' defaults, Muscle's control bounds; no passive curve: the
    // class's exponential.
    expect(rf).toMatchObject({
      model: 'Schutte1993Muscle_Deprecated',
      timeScale: 0.1,
      activation1: 7.667,
      activation2: 1.459854,
      damping: 0.1,
      pennationAngleAtOptimal: 0,
      minControl: 0,
      maxControl: 1,
    });
    expect(rf).not.toHaveProperty('passiveForceLengthCurve');
    expect(rf?.model === 'Schutte1993Muscle_Deprecated' && rf.tendonForceLengthCurve).toMatchObject({
      type: 'simmSpline',
      y: expect.arrayContaining([0.227, 345]),
    });
    for (const x of m.muscles) expect(createMuscleModel(x).equilibrium(0.5, 0.35)).toBeGreaterThan(0);
  });

  it('reads RigidTendonMuscle, its curves the defaults where the file has none', () => {
    const rigid = `<RigidTendonMuscle name="muscle">${path('muscle')}
      <max_isometric_force>100</max_isometric_force><optimal_fiber_length>0.2</optimal_fiber_length>
      <tendon_slack_length>0.1</tendon_slack_length>
      <force_velocity_curve><SimmSpline><x>-1 0 1</x><y>0 1 1.5</y></SimmSpline></force_velocity_curve>
    </RigidTendonMuscle>`;
    const [m] = parseOsim(model(rigid), 'x.osim').muscles;
    expect(m).toMatchObject({
      model: 'RigidTendonMuscle',
      maxIsometricForce: 100,
      minControl: 0,
      maxControl: 1,
      forceVelocityCurve: { type: 'simmSpline', x: [-1, 0, 1], y: [0, 1, 1.5] },
      passiveForceLengthCurve: { type: 'simmSpline', y: expect.arrayContaining([0.035, 1.17]) },
      activeForceLengthCurve: { type: 'simmSpline', y: expect.arrayContaining([0.993333]) },
    });
  });

  it('names the muscle for an unknown class and for a missing required property', () => {
    expect(() => parseOsim(model('<Delp1990Muscle_Deprecated name="vas_r"/>'), 'x.osim')).toThrow(
      /Delp1990Muscle_Deprecated\[vas_r\]: Delp1990Muscle_Deprecated 'vas_r' is not supported/,
    );
    const missing = MILLARD.replace('<tendon_slack_length>0.1</tendon_slack_length>', '');
    expect(() => parseOsim(model(missing), 'x.osim')).toThrow(OsimError);
    expect(() => parseOsim(model(missing), 'x.osim')).toThrow(/\[sar_r\]: missing <tendon_slack_length>/);
  });

  it('rejects an unknown tendon dynamics mode', () => {
    const bad = DEGROOTE.replace('>implicit<', '>sideways<');
    expect(() => parseOsim(model(bad), 'x.osim')).toThrow(/grac_r.*tendon_compliance_dynamics_mode/);
  });
});
