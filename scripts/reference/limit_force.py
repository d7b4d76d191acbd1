"""OpenSim 4.6's CoordinateLimitForce -> tests/fixtures/opensim/limit_force.json and limit_force_pendulum.osim.

Usage: .venv-osim/bin/python scripts/reference/limit_force.py   (~5 s)

1. The force itself (CoordinateLimitForce::calcLimitForce, a generalized force on its coordinate): on a pin
   coordinate (limits and transition in degrees, stiffness in N m/deg, damping in N m s/deg) and on a slider
   coordinate (m, N/m, N s/m), at a grid of values and speeds through and past both limits and transitions.
2. A pendulum (limit_force_pendulum.osim, written here): a rod on a pin, released horizontal, falling onto the
   limit force's lower limit; the pin angle every 0.01 s for 2 s (OpenSim's default integrator and accuracy).
"""

import opensim as osim
from osim_common import log, write_fixture, write_model

PENDULUM = "limit_force_pendulum.osim"
LIMITS = {
    "pin": {"upper_stiffness": 20.0, "upper_limit": 10.0, "lower_stiffness": 5.0, "lower_limit": -30.0,
            "damping": 0.05, "transition": 4.0},
    "slider": {"upper_stiffness": 800.0, "upper_limit": 0.05, "lower_stiffness": 300.0, "lower_limit": -0.02,
               "damping": 2.0, "transition": 0.01},
}


def limit_xml(name, coordinate, p):
    return f"""
        <CoordinateLimitForce name="{name}">
          <coordinate>{coordinate}</coordinate>
          <upper_stiffness>{p['upper_stiffness']}</upper_stiffness>
          <upper_limit>{p['upper_limit']}</upper_limit>
          <lower_stiffness>{p['lower_stiffness']}</lower_stiffness>
          <lower_limit>{p['lower_limit']}</lower_limit>
          <damping>{p['damping']}</damping>
          <transition>{p['transition']}</transition>
        </CoordinateLimitForce>"""


def model_xml():
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="limit_force_pendulum">
    <gravity>0 -9.80665 0</gravity>
    <BodySet>
      <objects>
        <Body name="rod">
          <mass>2</mass>
          <mass_center>0.3 0 0</mass_center>
          <inertia>0.002 0.06 0.06 0 0 0</inertia>
        </Body>
        <Body name="block">
          <mass>1</mass>
          <mass_center>0 0 0</mass_center>
          <inertia>0.001 0.001 0.001 0 0 0</inertia>
        </Body>
      </objects>
    </BodySet>
    <JointSet>
      <objects>
        <PinJoint name="pin">
          <socket_parent_frame>/ground</socket_parent_frame>
          <socket_child_frame>/bodyset/rod</socket_child_frame>
          <coordinates>
            <Coordinate name="q_pin"><default_value>0</default_value><range>-3 3</range></Coordinate>
          </coordinates>
        </PinJoint>
        <SliderJoint name="slide">
          <socket_parent_frame>slide_parent</socket_parent_frame>
          <socket_child_frame>/bodyset/block</socket_child_frame>
          <coordinates>
            <Coordinate name="q_slide"><default_value>0</default_value><range>-1 1</range></Coordinate>
          </coordinates>
          <frames>
            <PhysicalOffsetFrame name="slide_parent">
              <socket_parent>/ground</socket_parent>
              <translation>1 0 0</translation>
              <orientation>0 0 1.5707963267948966</orientation>
            </PhysicalOffsetFrame>
          </frames>
        </SliderJoint>
      </objects>
    </JointSet>
    <ForceSet>
      <objects>{limit_xml("pin_limit", "q_pin", LIMITS["pin"])}{limit_xml("slide_limit", "q_slide", LIMITS["slider"])}
      </objects>
    </ForceSet>
  </Model>
</OpenSimDocument>
"""


def main():
    model, state = write_model(PENDULUM, model_xml())
    cs = model.getCoordinateSet()
    forces = {}
    for name, coordinate, values, speeds in (
        ("pin_limit", "q_pin", [x * 0.01 for x in range(-80, 41, 3)], [-2.0, 0.0, 1.5]),
        ("slide_limit", "q_slide", [x * 0.002 for x in range(-25, 41, 2)], [-0.5, 0.0, 0.3]),
    ):
        clf = osim.CoordinateLimitForce.safeDownCast(model.getForceSet().get(name))
        rows = []
        for q in values:
            for u in speeds:
                cs.get(coordinate).setValue(state, q, False)
                cs.get(coordinate).setSpeedValue(state, u)
                model.realizeVelocity(state)
                rows.append([q, u, clf.calcLimitForce(state)])
        forces[name] = rows
    # The pendulum released horizontal (the block left at rest on its slider's limit-free zone).
    state = model.initSystem()
    manager = osim.Manager(model)
    state.setTime(0.0)
    manager.initialize(state)
    rows = [[0.0, cs.get("q_pin").getValue(state)]]
    for k in range(1, 201):
        state = manager.integrate(k * 0.01)
        rows.append([state.getTime(), cs.get("q_pin").getValue(state)])
    write_fixture(
        "limit_force.json",
        {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/limit_force.py", "model": PENDULUM,
         "limits": LIMITS, "forces": forces, "pendulum": {"columns": ["time", "q_pin"], "rows": rows}},
    )
    log(f"pendulum at 2 s: {rows[-1][1]:.6f} rad")


if __name__ == "__main__":
    main()
