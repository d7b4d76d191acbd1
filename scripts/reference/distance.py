"""OpenSim 4.6's ConstantDistanceConstraint (Simbody's Rod): assembly, forward dynamics and moment arms
-> tests/fixtures/opensim/distance.json and tests/fixtures/opensim/loops/rod_four_bar.osim (written here).

Usage: .venv-osim/bin/python scripts/reference/distance.py   (~5 s)

- rod_four_bar (the generator's own, a 4.6 document): a crank pinned to the ground at the origin and a rocker
  pinned at (0.35, 0, 0), their tips held 0.4 m apart by a ConstantDistanceConstraint (a massless coupler rod,
  which pulls and pushes as the linkage swings), two muscles from the ground; OpenSim assembles it at initSystem
  (the defaults as goals); then it falls from rest for 2 s, its muscles off (integrator accuracy 1e-8), its
  coordinates and the rod's length error every 0.01 s; and at seeded assembled poses each muscle's length and computeMomentArm about
  both coordinates (which projects the coordinate's unit speed onto the constraint);
- knee_patella_ligament (opensim-core's OpenSim/Simulation/Test model, a 3.0 document: the patella on its own
  hinge on the femur, held to the tibia by its patellar ligament, a ConstantDistanceConstraint of 6.35 cm),
  tests/fixtures/opensim/loops/knee_patella_ligament.osim: assembled, then 1 s of its fall the same way.
"""

import math

import opensim as osim
from loops import coordinates, geometry, link, muscle, pin
from osim_common import FIXTURE_DIR, integrate_coordinates, log, write_fixture, write_model

ROD = "loops/rod_four_bar.osim"
KNEE = "loops/knee_patella_ligament.osim"
LENGTH = 0.4
REPORT_DT = 0.01


def rod_xml():
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="loops_rod_four_bar">
    <gravity>0 -9.80665 0</gravity>
    <BodySet>
      <objects>{link("crank", 0.2, 1.0)}{link("rocker", 0.3, 1.2)}
      </objects>
    </BodySet>
    <JointSet>
      <objects>{pin("ground_crank", "/ground", "/bodyset/crank", 0, "q_crank", 0.8)}{pin("ground_rocker", "/ground", "/bodyset/rocker", 0.35, "q_rocker", -2.136)}
      </objects>
    </JointSet>
    <ConstraintSet>
      <objects>
        <ConstantDistanceConstraint name="rod">
          <socket_body_1>/bodyset/crank</socket_body_1>
          <socket_body_2>/bodyset/rocker</socket_body_2>
          <location_body_1>0.2 0 0</location_body_1>
          <location_body_2>0.3 0 0</location_body_2>
          <constant_distance>{LENGTH}</constant_distance>
        </ConstantDistanceConstraint>
      </objects>
    </ConstraintSet>
    <ForceSet>
      <objects>{muscle("on_crank", [("/ground", -0.1, 0.3, 0.02), ("/bodyset/crank", 0.12, 0.02, 0)])}{muscle("on_rocker", [("/ground", 0.6, 0.2, 0), ("/bodyset/rocker", 0.15, 0.02, 0.01)])}
      </objects>
    </ForceSet>
  </Model>
</OpenSimDocument>
"""


def rod_error(model, state):
    """|p2 - p1| - distance of the model's one ConstantDistanceConstraint (m)."""
    c = osim.ConstantDistanceConstraint.safeDownCast(model.getConstraintSet().get(0))
    model.realizePosition(state)
    p1 = c.getBody1().findStationLocationInGround(state, c.get_location_body_1())
    p2 = c.getBody2().findStationLocationInGround(state, c.get_location_body_2())
    return math.sqrt(sum((p2.get(i) - p1.get(i)) ** 2 for i in range(3))) - c.get_constant_distance()


def forward(model, state, duration):
    errors = []
    columns, rows, _ = integrate_coordinates(
        model, state, duration, 1e-8, REPORT_DT, assemble=False, each=lambda s: errors.append(abs(rod_error(model, s)))
    )
    return {"columns": columns, "rows": rows, "rod_error_m": max(errors)}


def main():
    out = {"opensim_version": osim.GetVersionAndDate()}
    model, state = write_model(ROD, rod_xml())
    out["rod_four_bar"] = {
        "model": ROD,
        "assembled": coordinates(model, state),
        "assembled_error_m": rod_error(model, state),
        "geometry": geometry(model, model.initSystem()),
    }
    # The fall without the muscles (the test takes them out too): the rod's dynamics alone.
    model, state = write_model(ROD, rod_xml())
    for i in range(model.getForceSet().getSize()):
        model.getForceSet().get(i).set_appliesForce(False)
    state = model.initSystem()
    out["rod_four_bar"]["forward"] = forward(model, state, 2.0)
    log("rod four-bar: assembled", out["rod_four_bar"]["assembled"], "rod error", out["rod_four_bar"]["forward"]["rod_error_m"])
    osim.Logger.setLevelString("error")
    knee = osim.Model(f"{FIXTURE_DIR}/{KNEE}")
    state = knee.initSystem()
    out["knee_patella_ligament"] = {"model": KNEE, "assembled": coordinates(knee, state), "forward": forward(knee, state, 1.0)}
    log("knee: assembled", out["knee_patella_ligament"]["assembled"], "rod error", out["knee_patella_ligament"]["forward"]["rod_error_m"])
    write_fixture("distance.json", out)


if __name__ == "__main__":
    main()
