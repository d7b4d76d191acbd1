// The .osim reader on the forces between two bodies and the path forces: PointToPointSpring, BushingForce (its
// frames: the force's own offset frames, a body), Ligament and PathSpring; OpenSim 4.6's defaults for what a file
// leaves out, an older document's properties brought to 4.6's sockets and frames as OpenSim 4.6 writes them, and
// errors that name the force.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { OsimError, parseOsim } from '../../../src/model/osim/parse.ts';
import { isThelenModel } from '../../../src/model/schema.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = (file: string) => readFileSync(here(`../../fixtures/opensim/forces/${file}`), 'utf8');

const pin = `<PinJoint name="pin"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/arm</socket_child_frame>
  <coordinates><Coordinate name="q"><default_value>0</default_value><range>-3 3</range></Coordinate></coordinates></PinJoint>`;
const path = `<GeometryPath><PathPointSet><objects>
  <PathPoint name="P1"><socket_parent_frame>/ground</socket_parent_frame><location>0 0.1 0</location></PathPoint>
  <PathPoint name="P2"><socket_parent_frame>/bodyset/arm</socket_parent_frame><location>0 -0.3 0</location></PathPoint>
  </objects></PathPointSet></GeometryPath>`;
const model = (forces: string) => `<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600"><Model name="Tiny">
  <BodySet><objects><Body name="arm"><mass>1</mass><mass_center>0 -0.2 0</mass_center><inertia>0.1 0.01 0.1 0 0 0</inertia></Body></objects></BodySet>
  <JointSet><objects>${pin}</objects></JointSet>
  <ForceSet><objects>${forces}</objects></ForceSet>
</Model></OpenSimDocument>`;
const parse = (forces: string) => parseOsim(model(forces), 'tiny.osim');
const refusal = (forces: string) => {
  try {
    parse(forces);
  } catch (e) {
    expect(e).toBeInstanceOf(OsimError);
    return (e as Error).message;
  }
  throw new Error('parsed');
};

describe('reading PointToPointSpring, BushingForce, Ligament and PathSpring', () => {
  it("takes OpenSim 4.6's defaults for what a file leaves out", () => {
    const m =
      parse(`<PointToPointSpring name="s"><socket_body1>/ground</socket_body1><socket_body2>/bodyset/arm</socket_body2></PointToPointSpring>
      <BushingForce name="b"><socket_frame1>/ground</socket_frame1><socket_frame2>/bodyset/arm</socket_frame2></BushingForce>
      <Ligament name="l">${path}<resting_length>0.3</resting_length></Ligament>`);
    expect(isThelenModel(m)).toBe(false);
    expect(m.springs).toEqual([
      {
        name: 's',
        body1: 'ground',
        body2: 'arm',
        point1: [0, 0, 0],
        point2: [0, 0, 0],
        stiffness: 1,
        restLength: 0,
      },
    ]);
    const identity = { translation: [0, 0, 0], orientation: [0, 0, 0] };
    expect(m.bushings).toEqual([
      {
        name: 'b',
        body1: 'ground',
        frame1: identity,
        body2: 'arm',
        frame2: identity,
        rotationalStiffness: [0, 0, 0],
        translationalStiffness: [0, 0, 0],
        rotationalDamping: [0, 0, 0],
        translationalDamping: [0, 0, 0],
      },
    ]);
    // Ligament::constructProperties: pcsa_force 0 and its 13-point SimmSpline.
    const l = m.pathForces![0]!;
    expect(l).toMatchObject({ kind: 'Ligament', name: 'l', restingLength: 0.3, pcsaForce: 0 });
    expect(l.kind === 'Ligament' && l.forceLengthCurve).toMatchObject({ type: 'simmSpline' });
    expect(
      l.kind === 'Ligament' && l.forceLengthCurve.type === 'simmSpline' && l.forceLengthCurve.x.length,
    ).toBe(13);
    expect(l.path.map((p) => p.body)).toEqual(['ground', 'arm']);
  });

  it("reads a bushing's own offset frames and a Ligament's curve in either spelling", () => {
    const m =
      parse(`<BushingForce name="b"><socket_frame1>g_off</socket_frame1><socket_frame2>arm_off</socket_frame2>
        <frames><PhysicalOffsetFrame name="g_off"><socket_parent>/ground</socket_parent><translation>1 2 3</translation><orientation>0.1 0 0</orientation></PhysicalOffsetFrame>
        <PhysicalOffsetFrame name="arm_off"><socket_parent>/bodyset/arm</socket_parent><translation>0 -0.5 0</translation><orientation>0 0.2 0</orientation></PhysicalOffsetFrame></frames>
        <rotational_stiffness>1 2 3</rotational_stiffness><translational_damping>4 5 6</translational_damping></BushingForce>
      <Ligament name="a">${path}<resting_length>0.3</resting_length><force_length_curve><LinearFunction><coefficients>2 0</coefficients></LinearFunction></force_length_curve></Ligament>
      <PathSpring name="p">${path}<resting_length>0.2</resting_length><stiffness>10</stiffness><dissipation>0.5</dissipation></PathSpring>`);
    expect(m.bushings![0]).toMatchObject({
      body1: 'ground',
      frame1: { translation: [1, 2, 3], orientation: [0.1, 0, 0] },
      body2: 'arm',
      frame2: { translation: [0, -0.5, 0], orientation: [0, 0.2, 0] },
      rotationalStiffness: [1, 2, 3],
      translationalDamping: [4, 5, 6],
    });
    expect(m.pathForces).toMatchObject([
      { kind: 'Ligament', forceLengthCurve: { type: 'linear', coefficients: [2, 0] } },
      { kind: 'PathSpring', restingLength: 0.2, stiffness: 10, dissipation: 0.5 },
    ]);
  });

  it('brings Version 30000 documents to the sockets and frames OpenSim 4.6 writes for them', () => {
    // What OpenSim 4.6's printToXML wrote after reading each file: socket_frame1 ground_offset on a frame at
    // 1 2 3 / -0.5 0 0.5 of the ground, socket_frame2 ball_offset at 4 5 6 / 0.1 0.2 0.3 of the ball.
    const offset = parseOsim(fixture('BushingForceOffsetModel_30000.osim'), 'x.osim').bushings![0]!;
    expect(offset).toMatchObject({
      body1: 'ground',
      frame1: { translation: [1, 2, 3], orientation: [-0.5, 0, 0.5] },
      body2: 'ball',
      frame2: { translation: [4, 5, 6], orientation: [0.1, 0.2, 0.3] },
      rotationalStiffness: [15, 21, 30],
      rotationalDamping: [0.4, 0.5, 0.6],
    });
    // socket_frame1 /ground and socket_frame2 /bodyset/ball: no offset frames where both are zero.
    const plain = parseOsim(fixture('BushingForceModel_30000.osim'), 'x.osim').bushings![0]!;
    expect(plain).toMatchObject({ body1: 'ground', frame1: { translation: [0, 0, 0] }, body2: 'ball' });
    const block = fixture('bouncing_block_30000.osim').replace(
      /<PointOnLineConstraint[\s\S]*?<\/PointOnLineConstraint>/g,
      '',
    );
    const m = parseOsim(block, 'x.osim');
    // socket_body1 /bodyset/block, socket_body2 /bodyset/link2; the hip bushing's frame2 link1_offset at 0 0.5 0.
    expect(m.springs).toEqual([
      {
        name: 'spring',
        body1: 'block',
        body2: 'link2',
        point1: [0, 0, 0],
        point2: [0, 0, 0],
        stiffness: 2000,
        restLength: 0.8,
      },
    ]);
    expect(m.bushings![0]).toMatchObject({
      body1: 'block',
      body2: 'link1',
      frame2: { translation: [0, 0.5, 0] },
    });
    const toy = parseOsim(fixture('toyLigamentModel.osim'), 'x.osim');
    expect(toy.pathForces!.map((f) => [f.kind, f.name, f.restingLength])).toEqual([
      ['Ligament', 'lateralLigament', 0.14],
      ['Ligament', 'MedialLigament', 0.14],
      ['Ligament', 'internalLigament', 0.04],
      ['Ligament', 'crossLigament', 0.147],
    ]);
  });

  it('refuses what it does not compute, naming the force', () => {
    expect(
      refusal(
        `<Ligament name="l">${path}<resting_length>0.3</resting_length><Sine name="force_length_curve"><amplitude>1</amplitude></Sine></Ligament>`,
      ),
    ).toMatch(/Ligament 'l': force_length_curve <Sine> is not supported/);
    expect(
      refusal(`<PointToPointSpring name="s"><socket_body1>arm_off</socket_body1><socket_body2>/ground</socket_body2>
        <frames><PhysicalOffsetFrame name="arm_off"><socket_parent>/bodyset/arm</socket_parent><translation>0 1 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames></PointToPointSpring>`),
    ).toMatch(/PointToPointSpring 's' on an offset frame is not supported/);
    expect(
      refusal(
        `<BushingForce name="b"><socket_frame1>/ground</socket_frame1><socket_frame2>/bodyset/arm</socket_frame2><rotational_stiffness>1 -2 3</rotational_stiffness></BushingForce>`,
      ),
    ).toMatch(/rotational_stiffness: BushingForce 'b' needs values >= 0/);
    expect(
      refusal(
        `<PathSpring name="p">${path}<stiffness>10</stiffness><dissipation>0</dissipation></PathSpring>`,
      ),
    ).toMatch(/PathSpring\[p\].*resting_length/);
    expect(refusal(`<BushingForce name="b"><socket_frame1>/ground</socket_frame1></BushingForce>`)).toMatch(
      /BushingForce 'b': missing <socket_frame2>/,
    );
  });
});

const fns = (name: string, ...xs: string[]) =>
  `<FunctionSet name="${name}"><objects>${xs.join('')}</objects></FunctionSet>`;
const c = (x: number) => `<Constant><value>${x}</value></Constant>`;

describe('reading PrescribedForce', () => {
  it("takes OpenSim 4.6's defaults and reads the functions of time on a body's offset frame", () => {
    const m =
      parse(`<PrescribedForce name="push"><socket_frame>/bodyset/arm</socket_frame>${fns('forceFunctions', c(1), '<LinearFunction><coefficients>2 -1</coefficients></LinearFunction>', '<PiecewiseLinearFunction><x>0 1</x><y>0 3</y></PiecewiseLinearFunction>')}
      <FunctionSet name="pointFunctions"><objects /></FunctionSet></PrescribedForce>`);
    expect(isThelenModel(m)).toBe(false);
    expect(m.prescribedForces).toEqual([
      {
        name: 'push',
        body: 'arm',
        frame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
        force: [
          { type: 'constant', value: 1 },
          { type: 'linear', coefficients: [2, -1] },
          { type: 'piecewiseLinear', x: [0, 1], y: [0, 3] },
        ],
        // PrescribedForce::constructProperties: forceIsGlobal true, pointIsGlobal false.
        forceIsGlobal: true,
        pointIsGlobal: false,
      },
    ]);
    const onFrame = parseOsim(
      model(`<PrescribedForce name="turn"><socket_frame>/bodyset/arm/arm_off</socket_frame>
        <forceIsGlobal>false</forceIsGlobal><pointIsGlobal>true</pointIsGlobal>${fns('torqueFunctions', c(0), c(0), '<PolynomialFunction><coefficients>1 0 2</coefficients></PolynomialFunction>')}</PrescribedForce>`).replace(
        '<Body name="arm">',
        '<Body name="arm"><components><PhysicalOffsetFrame name="arm_off"><socket_parent>..</socket_parent><translation>0 -0.1 0</translation><orientation>0 0 0.3</orientation></PhysicalOffsetFrame></components>',
      ),
      'tiny.osim',
    );
    expect(onFrame.prescribedForces![0]).toMatchObject({
      body: 'arm',
      frame: { translation: [0, -0.1, 0], orientation: [0, 0, 0.3] },
      torque: [{ value: 0 }, { value: 0 }, { type: 'polynomial', coefficients: [1, 0, 2] }],
      forceIsGlobal: false,
      pointIsGlobal: true,
    });
    expect(onFrame.prescribedForces![0]!.force).toBeUndefined();
  });

  it("brings an older document's body to the socket frame (PrescribedForce::updateFromXMLNode)", () => {
    const old =
      model(`<PrescribedForce name="push"><isDisabled>false</isDisabled><body>arm</body>${fns('forceFunctions', c(1), c(2), c(3))}</PrescribedForce>
      <PrescribedForce name="off"><isDisabled>true</isDisabled><body>arm</body></PrescribedForce>`)
        .replace('Version="40600"', 'Version="30000"')
        .replace(/<PinJoint[\s\S]*<\/PinJoint>/, '')
        .replace(
          '<mass>1</mass>',
          `<mass>1</mass><Joint><PinJoint name="pin"><parent_body>ground</parent_body><location_in_parent>0 0 0</location_in_parent><orientation_in_parent>0 0 0</orientation_in_parent><location>0 0 0</location><orientation>0 0 0</orientation>
          <CoordinateSet><objects><Coordinate name="q"><default_value>0</default_value><range>-3 3</range></Coordinate></objects></CoordinateSet></PinJoint></Joint>`,
        );
    const m = parseOsim(old, 'old.osim');
    expect(m.prescribedForces).toMatchObject([
      { name: 'push', body: 'arm', force: [{ value: 1 }, { value: 2 }, { value: 3 }] },
    ]);
  });

  it('refuses a missing or unknown frame, a FunctionSet not of three and a function it does not compute, naming the force', () => {
    expect(
      refusal(`<PrescribedForce name="p">${fns('forceFunctions', c(1), c(2), c(3))}</PrescribedForce>`),
    ).toMatch(/PrescribedForce 'p': missing <socket_frame>/);
    expect(
      refusal(
        `<PrescribedForce name="p"><socket_frame>/bodyset/leg</socket_frame>${fns('forceFunctions', c(1), c(2), c(3))}</PrescribedForce>`,
      ),
    ).toMatch(/PrescribedForce 'p' is on "\/bodyset\/leg", which names no body or frame of the model/);
    expect(
      refusal(
        `<PrescribedForce name="p"><socket_frame>/bodyset/arm</socket_frame>${fns('pointFunctions', c(1), c(2))}</PrescribedForce>`,
      ),
    ).toMatch(/PrescribedForce 'p': pointFunctions has 2 functions; three \(x, y, z\) or none are needed/);
    expect(
      refusal(
        `<PrescribedForce name="p"><socket_frame>/bodyset/arm</socket_frame>${fns('torqueFunctions', c(1), '<Sine><amplitude>1</amplitude></Sine>', c(3))}</PrescribedForce>`,
      ),
    ).toMatch(/PrescribedForce\[p\].*Sine: PrescribedForce 'p': torqueFunctions <Sine> is not supported/);
  });
});
