// Older .osim documents against OpenSim 4.6's own conversion of them: each legacy model (1.9, 2.x, 3.x, 4.0
// development versions; tests/fixtures/opensim/legacy/, written by scripts/reference/legacy.py) must parse to the same model and
// the same meshes as the document OpenSim 4.6 writes after reading it. Plus the upgrade's rules on small documents.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { attachedMeshes } from '../../../src/model/mesh/attached.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import { documentVersion, streamed, upgradeOsim } from '../../../src/model/osim/upgrade.ts';
import { readXml } from '../../../src/model/osim/xml.ts';

const legacy = (file: string) =>
  readFileSync(fileURLToPath(new URL(`../../fixtures/opensim/legacy/${file}`, import.meta.url)), 'utf8');

const MODELS = [
  { name: 'leg6dof9musc', version: 20303 },
  { name: 'arm26', version: 20303 },
  { name: 'double_pendulum', version: 30501 },
  { name: 'MovingPathPointMomentArmTest', version: 20001 },
  { name: 'subject_walk_armless_18musc', version: 30000 },
  { name: 'arm26_10901', version: 10901 },
  { name: 'Pendulum', version: 10905 },
];

/**
 * Every difference between two parsed values, as "path: a vs b". OpenSim 4.6 prints a SimmSpline's knots at 6
 * significant digits (in memory it holds the file's doubles: -2.0943951 is printed -2.0944), so knots under a
 * `function` only need to agree to that; everything else must be the same double.
 */
function differences(a: unknown, b: unknown, path = '', out: string[] = []): string[] {
  if (typeof a === 'number' && typeof b === 'number') {
    const knot = /\.function(\.function)*\.[xy]\.\d+$/.test(path);
    if (knot ? !(Math.abs(a - b) <= 5e-6 * Math.abs(b)) : !Object.is(a, b)) out.push(`${path}: ${a} vs ${b}`);
  } else if (typeof a === 'object' && a !== null && typeof b === 'object' && b !== null) {
    for (const k of new Set([...Object.keys(a), ...Object.keys(b)]))
      differences((a as Record<string, unknown>)[k], (b as Record<string, unknown>)[k], `${path}.${k}`, out);
  } else if (a !== b) out.push(`${path}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`);
  return out;
}

describe('older documents against OpenSim 4.6 reading and writing them', () => {
  for (const { name, version } of MODELS) {
    it(`${name} (Version ${version}) parses to the model and meshes OpenSim 4.6 writes for it`, () => {
      const old = legacy(`${name}.osim`);
      const written = legacy(`${name}.opensim46.osim`);
      expect(documentVersion(readXml(old))).toBe(version);
      const model = parseOsim(old, 'model.osim');
      expect(model.bodies.length).toBeGreaterThan(0);
      expect(differences(model, parseOsim(written, 'model.osim'))).toEqual([]);
      expect(differences(attachedMeshes(old), attachedMeshes(written))).toEqual([]);
    });
  }

  it('the fixtures cover what the upgrade converts', () => {
    const all = MODELS.map((m) => legacy(`${m.name}.osim`)).join('\n');
    for (const element of [
      '<Joint>',
      '<inertia_xx>',
      '<location_in_parent>',
      '<CoordinateSet>',
      '<connectors>',
      '<MovingPathPoint',
      '<ConditionalPathPoint',
      '<NaturalCubicSpline',
      '<WrapCylinder',
      '<PathWrap',
      '<DisplayGeometry>',
      '<defaults>',
      '<isDisabled>',
    ]) {
      expect(all, element).toContain(element);
    }
    // A moving point's spline knots of more than 6 digits (where the printed file rounds them).
    expect(legacy('MovingPathPointMomentArmTest.osim')).toContain('-2.09439509999999980000');
  });
});

const doc = (version: number, model: string) =>
  `<?xml version="1.0"?><OpenSimDocument Version="${version}"><Model name="m">${model}</Model></OpenSimDocument>`;

const BODY = (name: string, joint: string, extra = '') => `
  <Body name="${name}"><mass>2</mass><mass_center>0 0 0</mass_center>
    <inertia_xx>0.123456789</inertia_xx><inertia_yy>0.2</inertia_yy>
    <Joint>${joint}</Joint>${extra}</Body>`;

const PIN = (name: string, parent: string, extra = '') => `
  <PinJoint name="${name}"><parent_body>${parent}</parent_body>
    <location_in_parent>0.1234567891 0 0</location_in_parent><orientation_in_parent>0 0 0</orientation_in_parent>
    <location>0 0.5 0</location><orientation>0 0 0</orientation>
    <CoordinateSet><objects><Coordinate name="${name}_q"><motion_type>rotational</motion_type>
      <range>-1 1</range></Coordinate></objects></CoordinateSet>${extra}</PinJoint>`;

const GROUND = '<Body name="ground"><mass>0</mass><Joint/></Body>';

describe('upgradeOsim on small documents', () => {
  it('streams converted numbers as C++ does: 6 significant digits', () => {
    expect(streamed(0.1234567891)).toBe('0.123457');
    expect(streamed(-2.0943951)).toBe('-2.0944');
    expect(streamed(1e-7)).toBe('1e-7');
    expect(Number(streamed(1e-7))).toBe(1e-7);
    expect(streamed(0)).toBe('0');
  });

  it("moves each body's joint to the JointSet, on offset frames at 6 digits, and fills the inertia as Body.cpp", () => {
    const xml = doc(30000, `<BodySet><objects>${GROUND}${BODY('a', PIN('j', 'ground'))}</objects></BodySet>`);
    const model = parseOsim(xml, 'm.osim');
    expect(model.bodies).toEqual([
      { name: 'a', mass: 2, massCenter: [0, 0, 0], inertia: [0.123457, 0.2, 1, 0, 0, 0] },
    ]);
    expect(model.joints).toEqual([
      {
        name: 'j',
        parent: 'ground',
        child: 'a',
        parentFrame: { translation: [0.123457, 0, 0], orientation: [0, 0, 0] },
        childFrame: { translation: [0, 0.5, 0], orientation: [0, 0, 0] },
        type: 'PinJoint',
        coordinates: ['j_q'],
      },
    ]);
    expect(model.coordinates.map((c) => [c.name, c.joint, c.motionType, c.range])).toEqual([
      ['j_q', 'j', 'rotational', [-1, 1]],
    ]);
  });

  it('names an unnamed joint by its type and a repeated one with a count, as OpenSim 4', () => {
    const a = BODY('a', PIN('', 'ground').replace('name=""', ''));
    const b = BODY('b', PIN('j', 'a'));
    const c = BODY('c', PIN('j', 'b').replace('j_q', 'k_q'));
    const model = parseOsim(
      doc(30000, `<BodySet><objects>${GROUND}${a}${b}${c}</objects></BodySet>`),
      'm.osim',
    );
    expect(model.joints.map((j) => j.name)).toEqual(['pinjoint', 'j', 'j_0']);
  });

  it('takes what an object leaves out from the <defaults> of its type', () => {
    const muscle = (name: string, extra: string) => `
      <Thelen2003Muscle name="${name}"><GeometryPath><PathPointSet><objects>
        <PathPoint name="p1"><location>0 0 0</location><body>ground</body></PathPoint>
        <PathPoint name="p2"><location>0 0.1 0</location><body>a</body></PathPoint>
      </objects></PathPointSet></GeometryPath>
      <max_isometric_force>100</max_isometric_force><optimal_fiber_length>0.1</optimal_fiber_length>
      <tendon_slack_length>0.2</tendon_slack_length>${extra}</Thelen2003Muscle>`;
    const xml = doc(
      30000,
      `<defaults><Thelen2003Muscle name="default"><FmaxTendonStrain>0.033</FmaxTendonStrain>
         <max_isometric_force>1</max_isometric_force></Thelen2003Muscle></defaults>
       <BodySet><objects>${GROUND}${BODY('a', PIN('j', 'ground'))}</objects></BodySet>
       <ForceSet><objects>${muscle('m1', '')}${muscle('m2', '<FmaxTendonStrain>0.05</FmaxTendonStrain>')}
         ${muscle('off', '<isDisabled>true</isDisabled>')}</objects></ForceSet>`,
    );
    const muscles = parseOsim(xml, 'm.osim').muscles;
    // A disabled force (isDisabled true, appliesForce false in 4.x) adds nothing and is read past.
    expect(muscles.map((m) => m.name)).toEqual(['m1', 'm2']);
    expect(muscles.map((m) => ('fmaxTendonStrain' in m ? m.fmaxTendonStrain : 0))).toEqual([0.033, 0.05]);
    expect(muscles.map((m) => m.maxIsometricForce)).toEqual([100, 100]);
    expect(muscles[0]!.path.map((p) => p.body)).toEqual(['ground', 'a']);
  });

  it('converts a 1.9 PointActuator (before 10905) as PointActuator.cpp does: renamed, in ground, the other way', () => {
    const tree = upgradeOsim(
      readXml(
        `<OpenSimDocument Version="10901"><Model name="m"><ForceSet><objects><PointActuator name="p">
           <body_B>a</body_B><point_B>0 1 0</point_B><direction_A>1 0 -0.5</direction_A>
           </PointActuator><PointActuator name="q"><body_B>a</body_B><force_is_global>false</force_is_global>
           </PointActuator></objects></ForceSet></Model></OpenSimDocument>`,
      ),
    );
    const p = tree.children[0]!.children[0]!.children[0]!.children[0]!;
    const text = (tag: string) => p.children.filter((c) => c.tag === tag).map((c) => c.text);
    expect(text('body')).toEqual(['a']);
    expect(text('point')).toEqual(['0 1 0']);
    expect(text('direction')).toEqual(['-1 0 0.5']);
    expect(text('force_is_global')).toEqual(['true']);
    expect(p.children.map((c) => c.tag)).not.toContain('body_B');
    // A force_is_global the file gives is read after the conversion's true, so it stands.
    const q = tree.children[0]!.children[0]!.children[0]!.children[1]!;
    expect(q.children.filter((c) => c.tag === 'force_is_global').map((c) => c.text)).toEqual(['false']);
  });

  it('converts a 1.9 TorqueActuator (before 10905) as TorqueActuator.cpp does: its bodies swapped, its axis the other way', () => {
    const tree = upgradeOsim(
      readXml(
        `<OpenSimDocument Version="10904"><Model name="m"><ForceSet><objects><TorqueActuator name="t">
           <body_A>a</body_A><body_B>b</body_B><direction_A>0 0.6 -0.8</direction_A>
           </TorqueActuator></objects></ForceSet></Model></OpenSimDocument>`,
      ),
    );
    const t = tree.children[0]!.children[0]!.children[0]!.children[0]!;
    const text = (tag: string) => t.children.filter((c) => c.tag === tag).map((c) => c.text);
    expect([text('bodyA'), text('bodyB'), text('axis')]).toEqual([['b'], ['a'], ['0 -0.6 0.8']]);
  });

  it('takes a reversed PinJoint the other way round, its axis turned over, as Joint.cpp swaps its frames', () => {
    const xml = doc(
      30000,
      `<BodySet><objects>${GROUND}${BODY('a', PIN('j', 'ground', '<reverse>true</reverse>'))}</objects></BodySet>`,
    );
    const joint = parseOsim(xml, 'm.osim').joints[0]!;
    expect(joint.type).toBe('CustomJoint');
    if (joint.type !== 'CustomJoint') return;
    expect([joint.parent, joint.child]).toEqual(['ground', 'a']);
    expect(joint.parentFrame.translation).toEqual([0.123457, 0, 0]);
    expect(joint.spatialTransform[0]).toEqual({
      name: 'rotation1',
      axis: [0, 0, -1],
      coordinates: ['j_q'],
      function: { type: 'linear', coefficients: [1, 0] },
    });
    expect(joint.spatialTransform.slice(1).every((a) => a.coordinates.length === 0)).toBe(true);
  });

  it('refuses what it cannot convert, naming it', () => {
    expect(() =>
      upgradeOsim(readXml('<OpenSimDocument Version="10900"><Model name="m"/></OpenSimDocument>')),
    ).toThrow(
      'OpenSimDocument: an OpenSim file of Version 10900 is not supported (OpenSim 4.6 reads 10901 and later); open and save it in OpenSim 3.3 first',
    );
    const reversed = doc(
      30000,
      `<BodySet><objects>${GROUND}${BODY('a', '<BallJoint name="j"><parent_body>ground</parent_body><reverse>true</reverse></BallJoint>')}</objects></BodySet>`,
    );
    expect(() => parseOsim(reversed, 'm.osim')).toThrow(
      'Body[a]/Joint/BallJoint[j]/reverse: a reversed BallJoint (<reverse>true</reverse>) is not supported (a reversed PinJoint, SliderJoint or WeldJoint is)',
    );
    const noParent = doc(30000, `<BodySet><objects>${BODY('a', '<PinJoint name="j"/>')}</objects></BodySet>`);
    expect(() => parseOsim(noParent, 'm.osim')).toThrow('Body[a]/Joint/PinJoint[j]: missing <parent_body>');
    expect(() => parseOsim(doc(30000, `<BodySet><objects>${GROUND}</objects></BodySet>`), 'm.osim')).toThrow(
      'BodySet/objects: the model has no Body besides the ground, so nothing can move',
    );
    expect(() =>
      upgradeOsim(readXml('<OpenSimDocument Version="x"><Model name="m"/></OpenSimDocument>')),
    ).toThrow('Version "x" is not a version number');
  });

  it("brings an old PointConstraint's, PointOnLineConstraint's and ConstantDistanceConstraint's bodies and a WeldConstraint's located bodies to sockets and frames", () => {
    const bodies = `${GROUND}${BODY('a', PIN('j', 'ground'))}${BODY('b', PIN('k', 'a'))}`;
    const constraints = `<ConstraintSet><objects>
      <PointConstraint name="p"><isDisabled>false</isDisabled><body_1>ground</body_1>
        <location_body_1>-0.06365 0.88207 0</location_body_1><body_2>b</body_2></PointConstraint>
      <WeldConstraint><body_1> b </body_1><body_2>a</body_2><location_body_1>0 0 0</location_body_1>
        <orientation_body_1>0 0 0</orientation_body_1><location_body_2>0 -0.4832031 0</location_body_2>
        <orientation_body_2>0.1 0 0</orientation_body_2></WeldConstraint>
      <PointOnLineConstraint name="l"><isDisabled>false</isDisabled><line_body>ground</line_body>
        <line_direction_vec>0 1 0</line_direction_vec><point_on_line>0 0 0</point_on_line>
        <follower_body>a</follower_body><point_on_follower>0 0.1 0</point_on_follower></PointOnLineConstraint>
      <ConstantDistanceConstraint name="rod"><body_1>a</body_1><body_2>b</body_2>
        <location_body_1>0.0021 0.0015 0.0001</location_body_1><location_body_2>0.039 -0.0822 0</location_body_2>
        <constant_distance>0.0635</constant_distance></ConstantDistanceConstraint>
      <PointConstraint name="off"><isDisabled>true</isDisabled></PointConstraint></objects></ConstraintSet>`;
    const model = parseOsim(
      doc(30000, `<BodySet><objects>${bodies}</objects></BodySet>${constraints}`),
      'm.osim',
    );
    expect(model.bodyConstraints).toEqual([
      {
        kind: 'point',
        name: 'p',
        body1: 'ground',
        point1: [-0.06365, 0.88207, 0],
        body2: 'b',
        point2: [0, 0, 0],
      },
      {
        kind: 'weld',
        name: 'weldconstraint',
        body1: 'b',
        frame1: { translation: [0, 0, 0], orientation: [0, 0, 0] },
        body2: 'a',
        frame2: { translation: [0, -0.483203, 0], orientation: [0.1, 0, 0] },
      },
      {
        kind: 'pointOnLine',
        name: 'l',
        body1: 'ground',
        point1: [0, 0, 0],
        direction: [0, 1, 0],
        body2: 'a',
        point2: [0, 0.1, 0],
      },
      {
        kind: 'distance',
        name: 'rod',
        body1: 'a',
        point1: [0.0021, 0.0015, 0.0001],
        body2: 'b',
        point2: [0.039, -0.0822, 0],
        distance: 0.0635,
      },
    ]);
  });

  it('leaves a 4.6 document as it is', () => {
    const xml = legacy('arm26.opensim46.osim');
    expect(upgradeOsim(readXml(xml))).toEqual(readXml(xml));
  });
});
