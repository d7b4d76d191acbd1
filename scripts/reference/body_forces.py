"""PrescribedForce and the body actuators (PointActuator, PointToPointActuator, TorqueActuator) as OpenSim 4.6
computes them, on two models of the script's own (written into tests/fixtures/opensim/forces/):

- prescribed_force.osim: an arm on a tilted pin from the ground, a forearm on a pin of another axis, a cart on a
  tilted slider; four PrescribedForces: on an offset frame of the forearm (force and torque in that frame, the
  point in it; SimmSpline, PiecewiseLinearFunction, PolynomialFunction, LinearFunction, Constant and
  MultiplierFunction of time), on the arm (force and point in ground), on the cart (force in its frame at its
  origin: no point functions) and a torque alone on the arm (in ground).
- body_actuators.osim: a thigh on a pin from the ground, a shank on a pin of another axis, a sled on a tilted
  slider; two PointActuators (direction and point in the body's frame; both in ground, control bounds), two
  PointToPointActuators (the points in the bodies' frames; in ground) and two TorqueActuators (the axis in body
  A's frame against body B; in ground against the ground). OpenSim 4.6 has no PistonActuator (opensim-core's
  CustomActuatorExample defines it, with PointToPointActuator's law): the tests read the PointToPointActuator as one.

(a) states: at seeded random coordinates, speeds 0, gravity 0 (the force alone moves the model), each force
alone (the others' appliesForce false, an actuator at its control and the others at 0): its generalized forces
M udot by coordinate (pins and a slider: one speed each, its coordinate's rate), a PrescribedForce's
getRecordValues (force and torque in ground, its point as OpenSim takes it), an actuator's getActuation; every
body's pose.
(b) forward: 1 s from the default pose at rest under gravity, every force acting (the actuators at constant
controls by a PrescribedController), OpenSim's Manager at accuracy 1e-9, every coordinate every 0.01 s.

Run: .venv-osim/bin/python scripts/reference/body_forces.py   # ~5 s -> tests/fixtures/opensim/body_forces.json
"""

import os
import random

import opensim as osim

from geometry_models import body, joint
from osim_common import (
    FIXTURE_DIR,
    bodies_at,
    coordinates,
    frame,
    integrate_coordinates,
    log,
    record_values,
    write_fixture,
    write_model,
)

SEED = 20261218
ACCURACY = 1e-9
PRESCRIBED = os.path.join("forces", "prescribed_force.osim")
ACTUATORS = os.path.join("forces", "body_actuators.osim")
STATES = 30
DURATION = 2.0
# The actuators' controls in the forward run.
CONTROLS = {"push_local": 0.3, "push_global": -0.4, "p2p_local": 0.4, "p2p_global": -0.5, "knee_torque": 0.2,
            "hip_torque": -0.3}
# The forward runs' length: the double pendulums swing wide and tumble (chaotically) after about 1 s.
FORWARD = 1.0


def bodies_and_joints(names):
    a, b, c = names
    bodies = [
        body(a, 1.5, "0.02 -0.2 0.01", "0.04 0.006 0.035 0.001 -0.0004 0.0006"),
        body(b, 0.9, "-0.01 -0.18 0.02", "0.02 0.003 0.018 -0.0005 0.0002 0.0003"),
        body(c, 2.0, "0.03 0.01 -0.02", "0.01 0.012 0.009 0 0.0001 0"),
    ]
    joints = [
        joint("PinJoint", f"{a}_pin", "ground", a, [(f"{a}_q", 0.3, -3, 3)], ("0 1.1 0", "0.2 -0.1 0.1"),
              ("0 0.02 0", "0 0 0")),
        joint("PinJoint", f"{b}_pin", a, b, [(f"{b}_q", -0.5, -3, 3)], ("0.01 -0.42 0.02", "-0.3 0.4 0"),
              ("0 0.01 0", "0 0 0.1")),
        joint("SliderJoint", f"{c}_slide", "ground", c, [(f"{c}_x", 0.2, -2, 2)], ("0.5 0.3 0.1", "0.1 0.2 -0.4"),
              ("0 0 0", "0 0 0")),
    ]
    return bodies, joints


def model_xml(name, names, forces):
    bodies, joints = bodies_and_joints(names)
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="{name}">
    <gravity>0 -9.80665 0</gravity>
    <BodySet><objects>{"".join(bodies)}</objects></BodySet>
    <JointSet><objects>{"".join(joints)}</objects></JointSet>
    <ForceSet><objects>{forces}
    </objects></ForceSet>
  </Model>
</OpenSimDocument>
"""


def function_set(name, functions):
    return f"""
          <FunctionSet name="{name}"><objects>{"".join(functions)}</objects></FunctionSet>"""


CONST = "<Constant><value>{}</value></Constant>".format
LINEAR = "<LinearFunction><coefficients>{} {}</coefficients></LinearFunction>".format
PIECEWISE = "<PiecewiseLinearFunction><x>0 0.5 1.2 2</x><y>{}</y></PiecewiseLinearFunction>".format
SPLINE = "<SimmSpline><x>0 0.4 0.9 1.5 2</x><y>{}</y></SimmSpline>".format
POLY = "<PolynomialFunction><coefficients>{}</coefficients></PolynomialFunction>".format


def prescribed_xml():
    forces = f"""
        <PrescribedForce name="on_frame">
          <socket_frame>/bodyset/forearm/forearm_offset</socket_frame>
          <forceIsGlobal>false</forceIsGlobal>
          <pointIsGlobal>false</pointIsGlobal>{function_set("forceFunctions", [SPLINE("0 4 -3 2 5"), PIECEWISE("1 -2 3 0"), POLY("1.5 -2 0.5")])}{function_set("pointFunctions", [LINEAR(0.02, 0.01), CONST(-0.03), '<MultiplierFunction><function><LinearFunction><coefficients>1 0.05</coefficients></LinearFunction></function><scale>0.4</scale></MultiplierFunction>'])}{function_set("torqueFunctions", [CONST(0.3), LINEAR(-0.2, 0.1), SPLINE("0.1 -0.2 0.3 0 0.2")])}
        </PrescribedForce>
        <PrescribedForce name="in_ground">
          <socket_frame>/bodyset/arm</socket_frame>
          <pointIsGlobal>true</pointIsGlobal>{function_set("forceFunctions", [CONST(2), LINEAR(-1.5, 0.5), PIECEWISE("0 3 -1 2")])}{function_set("pointFunctions", [PIECEWISE("0.1 0.05 0 -0.05"), CONST(0.8), LINEAR(0.02, -0.01)])}
        </PrescribedForce>
        <PrescribedForce name="at_origin">
          <socket_frame>/bodyset/cart</socket_frame>
          <forceIsGlobal>false</forceIsGlobal>{function_set("forceFunctions", [POLY("-1 2 3"), CONST(0), CONST(1)])}
        </PrescribedForce>
        <PrescribedForce name="torque_only">
          <socket_frame>/bodyset/arm</socket_frame>{function_set("torqueFunctions", [LINEAR(0.1, 0), CONST(-0.2), POLY("0.05 0.1")])}
        </PrescribedForce>"""
    xml = model_xml("prescribed_force", ("arm", "forearm", "cart"), forces)
    # The force's frame: an offset frame among the forearm's components (a PrescribedForce has no frames of its own).
    offset = frame("forearm_offset", "..", "0.03 -0.25 0.01", "0.3 -0.2 0.5")
    anchor = '<Body name="forearm">'
    return xml.replace(anchor, f"{anchor}<components>{offset}</components>", 1)


def actuators_xml():
    forces = """
        <PointActuator name="push_local">
          <body>shank</body>
          <point>0.02 -0.3 0.01</point>
          <direction>1 2 0.5</direction>
          <optimal_force>30</optimal_force>
        </PointActuator>
        <PointActuator name="push_global">
          <body>thigh</body>
          <point>0.1 0.9 0.05</point>
          <point_is_global>true</point_is_global>
          <direction>0 0.3 1</direction>
          <force_is_global>true</force_is_global>
          <optimal_force>20</optimal_force>
          <min_control>-0.5</min_control>
          <max_control>0.5</max_control>
        </PointActuator>
        <PointToPointActuator name="p2p_local">
          <bodyA>sled</bodyA>
          <bodyB>shank</bodyB>
          <pointA>0.05 0.02 -0.03</pointA>
          <pointB>-0.01 -0.35 0.02</pointB>
          <optimal_force>50</optimal_force>
        </PointToPointActuator>
        <PointToPointActuator name="p2p_global">
          <bodyA>thigh</bodyA>
          <bodyB>sled</bodyB>
          <points_are_global>true</points_are_global>
          <pointA>0.05 0.8 0.02</pointA>
          <pointB>0.5 0.35 0.1</pointB>
          <optimal_force>40</optimal_force>
        </PointToPointActuator>
        <TorqueActuator name="knee_torque">
          <bodyA>shank</bodyA>
          <bodyB>thigh</bodyB>
          <torque_is_global>false</torque_is_global>
          <axis>0.2 0.1 1</axis>
          <optimal_force>5</optimal_force>
        </TorqueActuator>
        <TorqueActuator name="hip_torque">
          <bodyA>thigh</bodyA>
          <bodyB>ground</bodyB>
          <axis>0.3 -0.2 1</axis>
          <optimal_force>8</optimal_force>
        </TorqueActuator>"""
    return model_xml("body_actuators", ("thigh", "shank", "sled"), forces)


def speed_slots(model, state):
    """Each coordinate's index in the state's speeds (each joint here has one speed per coordinate)."""
    cs = coordinates(model)
    for k, c in enumerate(cs):
        c.setSpeedValue(state, k + 1.0)
    u = state.getU()
    slots = {}
    for k, c in enumerate(cs):
        slots[c.getName()] = next(i for i in range(u.size()) if u.get(i) == k + 1.0)
        c.setSpeedValue(state, 0.0)
    return slots


def generalized_forces(model, state, slots):
    """M udot by coordinate at zero speeds and no gravity: the generalized forces of what acts."""
    model.realizeAcceleration(state)
    udot = state.getUDot()
    f = osim.Vector(udot.size(), 0.0)
    model.getMatterSubsystem().multiplyByM(state, udot, f)
    return {name: f.get(i) for name, i in slots.items()}


def set_controls(model, state, only, control):
    """Every actuator's control 0 but `only`'s (None: all 0)."""
    model.realizeVelocity(state)
    controls = model.updControls(state)
    for i in range(controls.size()):
        controls.set(i, 0.0)
    acts = model.getActuators()
    for i in range(acts.getSize()):
        a = acts.get(i)
        if a.getName() == only:
            a.addInControls(osim.Vector(1, control), controls)
    model.setControls(state, controls)


def states(path, rng, actuators):
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    model.setGravity(osim.Vec3(0, 0, 0))
    state = model.initSystem()
    slots = speed_slots(model, state)
    fs = model.getForceSet()
    rows = []
    for _ in range(STATES):
        t = rng.uniform(0, DURATION)
        q = {c.getName(): rng.uniform(-1.2, 1.2) for c in coordinates(model)}
        state.setTime(t)
        for c in coordinates(model):
            c.setValue(state, q[c.getName()], False)
            c.setSpeedValue(state, 0.0)
        row = {"t": t, "q": q, "bodies": None, "forces": {}}
        for i in range(fs.getSize()):
            f = fs.get(i)
            for j in range(fs.getSize()):
                fs.get(j).setAppliesForce(state, j == i)
            entry = {}
            if actuators:
                control = rng.uniform(-1, 1)
                set_controls(model, state, f.getName(), control)
                entry["control"] = control
                entry["generalized"] = generalized_forces(model, state, slots)
                entry["actuation"] = osim.ScalarActuator.safeDownCast(f).getActuation(state)
            else:
                entry["generalized"] = generalized_forces(model, state, slots)
                entry["record"] = record_values(f, state)
            row["forces"][f.getName()] = entry
        row["bodies"] = bodies_at(model, state)
        rows.append(row)
    return rows


def forward(path, actuators):
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    if actuators:
        controller = osim.PrescribedController()
        controller.setName("constant_controls")
        for name, u in CONTROLS.items():
            controller.addActuator(model.getActuators().get(name))
            controller.prescribeControlForActuator(name, osim.Constant(u))
        model.addController(controller)
    state = model.initSystem()
    columns, rows, _ = integrate_coordinates(model, state, FORWARD, ACCURACY)
    out = {"initial": {c.getName(): rows[0][k + 1] for k, c in enumerate(coordinates(model))}, "columns": columns,
           "rows": rows}
    if actuators:
        out["controls"] = CONTROLS
    return out


def main():
    rng = random.Random(SEED)
    write_model(PRESCRIBED, prescribed_xml())
    write_model(ACTUATORS, actuators_xml())
    out = {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/body_forces.py", "seed": SEED,
           "accuracy": ACCURACY, "states": {}, "forward": {}}
    for name, actuators in ((PRESCRIBED, False), (ACTUATORS, True)):
        path = os.path.join(FIXTURE_DIR, name)
        file = os.path.basename(name)
        out["states"][file] = states(path, rng, actuators)
        out["forward"][file] = forward(path, actuators)
        log(f"{file}: {STATES} states; at {FORWARD} s {out['forward'][file]['rows'][-1]}")
    write_fixture("body_forces.json", out)


if __name__ == "__main__":
    main()
