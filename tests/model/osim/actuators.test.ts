// The .osim reader on the body actuators: PointActuator, PointToPointActuator, PistonActuator (its 4.x frame
// sockets, on an offset frame too, and an older document's bodyA / bodyB, as opensim-core's CustomActuatorExample
// toyLeg.osim has them), the example's ControllableSpring and TorqueActuator; OpenSim 4.6's defaults for what a file leaves out, and errors that
// name the actuator.
import { describe, expect, it } from 'vitest';
import { ModelError } from '../../../src/model/load.ts';
import { fromFrame, transformPoint } from '../../../src/model/math/transform.ts';
import { OsimError, parseOsim } from '../../../src/model/osim/parse.ts';
import { isThelenModel } from '../../../src/model/schema.ts';

const model = (forces: string, version = 40600) => `<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="${version}"><Model name="Two">
  <BodySet><objects>
    <Body name="arm"><mass>1</mass><mass_center>0 -0.2 0</mass_center><inertia>0.1 0.01 0.1 0 0 0</inertia>
      <components><PhysicalOffsetFrame name="arm_off"><socket_parent>..</socket_parent><translation>0.1 -0.3 0.02</translation><orientation>0.2 -0.1 0.4</orientation></PhysicalOffsetFrame></components></Body>
    <Body name="hand"><mass>0.5</mass><inertia>0.01 0.01 0.01 0 0 0</inertia></Body></objects></BodySet>
  <JointSet><objects>
    <PinJoint name="shoulder"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/arm</socket_child_frame>
      <coordinates><Coordinate name="q1"><range>-3 3</range></Coordinate></coordinates></PinJoint>
    <PinJoint name="wrist"><socket_parent_frame>/bodyset/arm</socket_parent_frame><socket_child_frame>/bodyset/hand</socket_child_frame>
      <coordinates><Coordinate name="q2"><range>-3 3</range></Coordinate></coordinates></PinJoint></objects></JointSet>
  <ForceSet><objects>${forces}</objects></ForceSet>
</Model></OpenSimDocument>`;
const parse = (forces: string) => parseOsim(model(forces), 'two.osim');
const refusal = (forces: string) => {
  try {
    parse(forces);
  } catch (e) {
    expect(e instanceof OsimError || e instanceof ModelError).toBe(true);
    return (e as Error).message;
  }
  throw new Error('parsed');
};

describe('reading the body actuators', () => {
  it("takes OpenSim 4.6's defaults for what a file leaves out", () => {
    const m =
      parse(`<PointActuator name="p"><body>hand</body><min_control>-Inf</min_control><max_control>Inf</max_control></PointActuator>
      <PointToPointActuator name="pp"><bodyA>arm</bodyA><bodyB>hand</bodyB></PointToPointActuator>
      <PistonActuator name="piston"><socket_frameA>/bodyset/arm</socket_frameA><socket_frameB>/ground</socket_frameB></PistonActuator>
      <TorqueActuator name="t"><bodyA>hand</bodyA><bodyB>arm</bodyB><min_control>-2</min_control><max_control>3</max_control></TorqueActuator>`);
    expect(isThelenModel(m)).toBe(false);
    expect(m.bodyActuators).toEqual([
      // PointActuator::constructProperties; Actuator's unbounded controls.
      {
        kind: 'point',
        name: 'p',
        body: 'hand',
        point: [0, 0, 0],
        pointIsGlobal: false,
        direction: [1, 0, 0],
        forceIsGlobal: false,
        optimalForce: 1,
      },
      {
        kind: 'twoPoints',
        className: 'PointToPointActuator',
        name: 'pp',
        bodyA: 'arm',
        pointA: [0, 0, 0],
        bodyB: 'hand',
        pointB: [0, 0, 0],
        pointsAreGlobal: false,
        optimalForce: 1,
      },
      {
        kind: 'twoPoints',
        className: 'PistonActuator',
        name: 'piston',
        bodyA: 'arm',
        pointA: [0, 0, 0],
        bodyB: 'ground',
        pointB: [0, 0, 0],
        pointsAreGlobal: false,
        optimalForce: 1,
      },
      // TorqueActuator::constructProperties: torque_is_global true, the z axis.
      {
        kind: 'torque',
        name: 't',
        bodyA: 'hand',
        bodyB: 'arm',
        axis: [0, 0, 1],
        torqueIsGlobal: true,
        optimalForce: 1,
        minControl: -2,
        maxControl: 3,
      },
    ]);
  });

  it("keeps a PistonActuator's point on an offset frame in its body, and reads an older document's bodies", () => {
    const m =
      parse(`<PistonActuator name="piston"><socket_frameA>/bodyset/arm/arm_off</socket_frameA><socket_frameB>/bodyset/hand</socket_frameB>
      <pointA>0.01 0.02 -0.03</pointA><pointB>0 0.1 0</pointB><optimal_force>200</optimal_force></PistonActuator>`);
    const frame = { translation: [0.1, -0.3, 0.02], orientation: [0.2, -0.1, 0.4] } as const;
    const p = transformPoint(
      fromFrame({ translation: [...frame.translation], orientation: [...frame.orientation] }),
      {
        x: 0.01,
        y: 0.02,
        z: -0.03,
      },
    );
    expect(m.bodyActuators![0]).toMatchObject({
      bodyA: 'arm',
      pointA: [p.x, p.y, p.z],
      bodyB: 'hand',
      pointB: [0, 0.1, 0],
    });
    // toyLeg.osim (Version 20303): bodyA linkage1, bodyB block, pointA 0 0 0, optimal_force 200.
    const old =
      parse(`<PistonActuator name="piston"><bodyA>arm</bodyA><bodyB>hand</bodyB><points_are_global>false</points_are_global>
      <pointA>0 0 0</pointA><optimal_force>200</optimal_force></PistonActuator>`);
    expect(old.bodyActuators![0]).toMatchObject({
      className: 'PistonActuator',
      bodyA: 'arm',
      bodyB: 'hand',
      optimalForce: 200,
    });
    // ControllableSpring.h: a PistonActuator with a rest_length (default 1).
    const spring =
      parse(`<ControllableSpring name="spring"><bodyA>arm</bodyA><bodyB>hand</bodyB><optimal_force>2000</optimal_force></ControllableSpring>
      <ControllableSpring name="short"><socket_frameA>/ground</socket_frameA><socket_frameB>/bodyset/hand</socket_frameB><rest_length>0.4</rest_length></ControllableSpring>`);
    expect(spring.bodyActuators).toMatchObject([
      { className: 'ControllableSpring', bodyA: 'arm', bodyB: 'hand', restLength: 1, optimalForce: 2000 },
      { className: 'ControllableSpring', bodyA: 'ground', bodyB: 'hand', restLength: 0.4, optimalForce: 1 },
    ]);
  });

  it('refuses a missing or unknown body, a zero direction or axis and a control name taken, naming the actuator', () => {
    expect(refusal(`<PointActuator name="p"><point>0 0 0</point></PointActuator>`)).toMatch(
      /PointActuator 'p': missing <body>/,
    );
    expect(refusal(`<PointActuator name="p"><body>leg</body></PointActuator>`)).toMatch(
      /PointActuator\[p\]\/body: PointActuator 'p': "leg" is no body of the model/,
    );
    // PointActuator::extendConnectToModel looks its body up in the BodySet, which has no ground.
    expect(refusal(`<PointActuator name="p"><body>ground</body></PointActuator>`)).toMatch(
      /PointActuator 'p': "ground" is no body of the model/,
    );
    expect(
      refusal(`<PointActuator name="p"><body>arm</body><direction>0 0 0</direction></PointActuator>`),
    ).toMatch(/PointActuator 'p': a zero direction/);
    expect(refusal(`<PointToPointActuator name="pp"><bodyA>arm</bodyA></PointToPointActuator>`)).toMatch(
      /PointToPointActuator 'pp': missing <bodyB>/,
    );
    expect(
      refusal(
        `<PistonActuator name="piston"><socket_frameA>/bodyset/leg</socket_frameA><socket_frameB>/ground</socket_frameB></PistonActuator>`,
      ),
    ).toMatch(/PistonActuator 'piston' is on "\/bodyset\/leg", which names no body or frame of the model/);
    expect(
      refusal(
        `<TorqueActuator name="t"><bodyA>arm</bodyA><bodyB>hand</bodyB><axis>0 0 0</axis></TorqueActuator>`,
      ),
    ).toMatch(/TorqueActuator 't': a zero axis/);
    expect(
      refusal(`<TorqueActuator name="t"><bodyA>arm</bodyA><optimal_force>0</optimal_force></TorqueActuator>`),
    ).toMatch(/TorqueActuator 't' needs an optimal force above 0/);
    expect(
      refusal(
        `<CoordinateActuator name="m"><coordinate>q1</coordinate></CoordinateActuator><PointActuator name="m"><body>arm</body></PointActuator>`,
      ),
    ).toMatch(/duplicate name "m"/);
  });
});
