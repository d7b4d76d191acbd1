"""OpenSim 4.6's assembly and forward dynamics of models with body constraints -> tests/fixtures/opensim/loops.json
and tests/fixtures/opensim/loops/ (the four-bar written here, opensim-core's models copied without comments).

Usage: .venv-osim/bin/python scripts/reference/loops.py [opensim-core-dir]   (~2 s)
       (default ../opensim-core, a checkout of github.com/opensim-org/opensim-core; its test models are Apache 2.0)

1. A four-bar linkage (loops_four_bar.osim, written here): three links pinned in a chain from the ground, the
   third's end held on a ground point by a PointConstraint, its default angles not closing the loop. OpenSim
   assembles it at initSystem (Model::assemble: the coordinates' defaults as goals of weight 1, the constraint
   exact); the assembled coordinates, then the linkage falling under gravity from rest for 2 s, every 0.01 s
   (integrator accuracy 1e-8), with the constraint's violation (the two points' distance).
   A five-bar linkage (loops/five_bar.osim, written here: two degrees of freedom, one pin tilted, three muscles):
   at seeded assembled poses, each muscle's length and computeMomentArm about every coordinate (which projects
   the coordinate's unit speed onto the constraint, MomentArmSolver::computeCouplingVector).
2. opensim-core's PushUpToesOnGroundExactConstraints (four PointConstraints of the hands and toes on the ground,
   its pelvis translations free to satisfy them): the coordinates OpenSim assembles at initSystem.
   CoupledCoordinatesMPPsMomentArmTest (a WeldConstraint on a coupler's follower) is copied for its refusal.
"""

import math
import os
import random
import re
import sys

import opensim as osim
from osim_common import FIXTURE_DIR, log, write_fixture, write_model

FOUR_BAR = "loops/four_bar.osim"
FIVE_BAR = "loops/five_bar.osim"
SEED = 12
GEOMETRY_POSES = 6
DISTRIBUTION = (
    ("OpenSim/Simulation/Test/PushUpToesOnGroundExactConstraints.osim", True),
    ("OpenSim/Simulation/Test/CoupledCoordinatesMPPsMomentArmTest.osim", False),
)


def link(name, length, mass):
    # A rod along x from its proximal pin: centre of mass at the middle, a thin rod's inertia about it.
    i = mass * length * length / 12
    return f"""
        <Body name="{name}">
          <mass>{mass}</mass>
          <mass_center>{length / 2} 0 0</mass_center>
          <inertia>{i / 100} {i} {i} 0 0 0</inertia>
        </Body>"""


def pin(name, parent, child, at, q, default):
    return f"""
        <PinJoint name="{name}">
          <socket_parent_frame>{name}_parent</socket_parent_frame>
          <socket_child_frame>{child}</socket_child_frame>
          <coordinates>
            <Coordinate name="{q}"><default_value>{default}</default_value><range>-10 10</range></Coordinate>
          </coordinates>
          <frames>
            <PhysicalOffsetFrame name="{name}_parent">
              <socket_parent>{parent}</socket_parent>
              <translation>{at} 0 0</translation>
              <orientation>0 0 0</orientation>
            </PhysicalOffsetFrame>
          </frames>
        </PinJoint>"""


def four_bar_xml():
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="loops_four_bar">
    <gravity>0 -9.80665 0</gravity>
    <BodySet>
      <objects>{link("crank", 0.2, 1.0)}{link("coupler", 0.4, 1.5)}{link("rocker", 0.3, 1.2)}
      </objects>
    </BodySet>
    <JointSet>
      <objects>{pin("ground_crank", "/ground", "/bodyset/crank", 0, "q_crank", -0.9)}{pin("crank_coupler", "/bodyset/crank", "/bodyset/coupler", 0.2, "q_coupler", 1.6)}{pin("coupler_rocker", "/bodyset/coupler", "/bodyset/rocker", 0.4, "q_rocker", -2.5)}
      </objects>
    </JointSet>
    <ConstraintSet>
      <objects>
        <PointConstraint name="close">
          <socket_body_1>/bodyset/rocker</socket_body_1>
          <location_body_1>0.3 0 0</location_body_1>
          <socket_body_2>/ground</socket_body_2>
          <location_body_2>0.35 0 0</location_body_2>
        </PointConstraint>
      </objects>
    </ConstraintSet>
  </Model>
</OpenSimDocument>
"""


def muscle(name, points):
    pts = "".join(f"""
              <PathPoint name="{name}_{i}"><socket_parent_frame>{body}</socket_parent_frame>
                <location>{x} {y} {z}</location></PathPoint>""" for i, (body, x, y, z) in enumerate(points))
    return f"""
        <Thelen2003Muscle name="{name}">
          <GeometryPath name="path"><PathPointSet><objects>{pts}
          </objects></PathPointSet></GeometryPath>
          <max_isometric_force>500</max_isometric_force>
          <optimal_fiber_length>0.1</optimal_fiber_length>
          <tendon_slack_length>0.1</tendon_slack_length>
        </Thelen2003Muscle>"""


def five_bar_xml():
    # Four links pinned in a chain, the last one's end on a ground point: two degrees of freedom, so the moment
    # arms depend on how projectU weighs the speeds. The third pin is tilted, so the loop is not planar.
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="loops_five_bar">
    <gravity>0 -9.80665 0</gravity>
    <BodySet>
      <objects>{link("crank", 0.2, 1.0)}{link("second", 0.3, 1.2)}{link("third", 0.3, 1.2)}{link("rocker", 0.25, 1.0)}
      </objects>
    </BodySet>
    <JointSet>
      <objects>{pin("ground_crank", "/ground", "/bodyset/crank", 0, "q1", 1.2)}{pin("crank_second", "/bodyset/crank", "/bodyset/second", 0.2, "q2", -0.8)}{pin("second_third", "/bodyset/second", "/bodyset/third", 0.3, "q3", -0.9).replace("<orientation>0 0 0</orientation>", "<orientation>0.3 0 0</orientation>")}{pin("third_rocker", "/bodyset/third", "/bodyset/rocker", 0.3, "q4", -1.0)}
      </objects>
    </JointSet>
    <ConstraintSet>
      <objects>
        <PointConstraint name="close">
          <socket_body_1>/ground</socket_body_1>
          <location_body_1>0.45 -0.05 0</location_body_1>
          <socket_body_2>/bodyset/rocker</socket_body_2>
          <location_body_2>0.25 0 0</location_body_2>
        </PointConstraint>
      </objects>
    </ConstraintSet>
    <ForceSet>
      <objects>{muscle("across_crank", [("/ground", 0.2, 0.3, 0.02), ("/bodyset/second", 0.15, 0.02, 0)])}{muscle("crank_third", [("/bodyset/crank", 0.1, 0.02, 0.01), ("/bodyset/third", 0.2, 0, 0)])}{muscle("on_rocker", [("/ground", 0.5, 0.2, 0), ("/bodyset/third", 0.1, 0.03, 0), ("/bodyset/rocker", 0.1, 0, 0.02)])}
      </objects>
    </ForceSet>
  </Model>
</OpenSimDocument>
"""


def geometry(model, state):
    """Seeded poses (every coordinate uniform within +-0.3 of its default, then the model assembled as
    OpenSim assembles it), each with the coordinates, and per muscle its length and computeMomentArm about
    every coordinate."""
    rng = random.Random(SEED)
    cs = model.getCoordinateSet()
    muscles = model.getMuscles()
    poses = []
    for k in range(GEOMETRY_POSES):
        for i in range(cs.getSize()):
            c = cs.get(i)
            c.setValue(state, c.getDefaultValue() + (rng.uniform(-0.3, 0.3) if k > 0 else 0), False)
        model.assemble(state)
        model.realizePosition(state)
        entry = {"coordinates": coordinates(model, state), "muscles": {}}
        for j in range(muscles.getSize()):
            path = muscles.get(j).getGeometryPath()
            entry["muscles"][muscles.get(j).getName()] = {
                "length": path.getLength(state),
                "moment_arms": {cs.get(i).getName(): path.computeMomentArm(state, cs.get(i))
                                for i in range(cs.getSize())},
            }
        poses.append(entry)
    return poses


def coordinates(model, state):
    cs = model.getCoordinateSet()
    return {cs.get(i).getName(): cs.get(i).getValue(state) for i in range(cs.getSize())}


def violation(model, state):
    c = osim.PointConstraint.safeDownCast(model.getConstraintSet().get("close"))
    model.realizePosition(state)
    b1 = model.getBodySet().get("rocker")
    p1 = b1.findStationLocationInGround(state, osim.Vec3(0.3, 0, 0))
    return math.sqrt((p1.get(0) - 0.35) ** 2 + p1.get(1) ** 2 + p1.get(2) ** 2)


def main():
    model, state = write_model(FOUR_BAR, four_bar_xml())
    assembled = coordinates(model, state)
    names = list(assembled)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(1e-8)
    state.setTime(0.0)
    manager.initialize(state)
    rows = [[0.0, *[assembled[n] for n in names], violation(model, state)]]
    for k in range(1, 201):
        state = manager.integrate(k * 0.01)
        q = coordinates(model, state)
        rows.append([state.getTime(), *[q[n] for n in names], violation(model, state)])
    out = {
        "opensim_version": osim.GetVersion(),
        "generator": "scripts/reference/loops.py",
        "four_bar": {"model": FOUR_BAR, "assembled": assembled,
                     "forward": {"columns": ["time", *names, "violation"], "rows": rows}},
        "distribution": {},
    }
    log(f"four-bar assembled {assembled}, at 2 s {rows[-1]}")
    five, five_state = write_model(FIVE_BAR, five_bar_xml())
    out["five_bar"] = {"model": FIVE_BAR, "assembled": coordinates(five, five_state),
                       "geometry": geometry(five, five_state)}
    core = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "..",
                                                              "opensim-core")
    for source, assemble in DISTRIBUTION:
        with open(os.path.join(core, source), encoding="utf-8") as f:
            xml = re.sub(r"[ \t]*<!--.*?-->[ \t]*\r?\n?", "", f.read(), flags=re.S)
        name = os.path.basename(source)
        path = os.path.join(FIXTURE_DIR, "loops", name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(xml)
        if assemble:
            osim.Logger.setLevelString("error")
            m = osim.Model(path)
            out["distribution"][name] = coordinates(m, m.initSystem())
            log(f"{name}: assembled")
    write_fixture("loops.json", out)


if __name__ == "__main__":
    main()
