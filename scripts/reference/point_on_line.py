"""OpenSim 4.6's assembly and forward dynamics of a body held on a line by a PointOnLineConstraint
-> tests/fixtures/opensim/point_on_line.json and tests/fixtures/opensim/loops/bead_on_line.osim (written here).

Usage: .venv-osim/bin/python scripts/reference/point_on_line.py   (~1 s)

A bead (1 kg, unequal principal moments) on a FreeJoint from the ground, a point off its centre of mass held on a
ground line (tilted in all three axes, through a point off the origin) by a PointOnLineConstraint. OpenSim
assembles it at initSystem (the defaults, all 0, as goals; the constraint exact); then it falls from rest under
gravity for 1 s (integrator accuracy 1e-8), sliding along the line and tumbling: its coordinates every 0.01 s and
the follower point's distance from the line.
"""

import os

import opensim as osim
from osim_common import FIXTURE_DIR, integrate_coordinates, log, write_fixture, write_model

MODEL = "loops/bead_on_line.osim"
DIRECTION = (1.0, -0.6, 0.3)
POINT_ON_LINE = (0.05, 0.1, 0.0)
POINT_ON_FOLLOWER = (0.1, 0.05, -0.04)
DURATION = 1.0
REPORT_DT = 0.01


def build():
    m = osim.Model()
    m.setName("bead_on_line")
    b = osim.Body("bead", 1.0, osim.Vec3(0), osim.Inertia(0.02, 0.01, 0.015))
    m.addBody(b)
    m.addJoint(osim.FreeJoint("free", m.getGround(), osim.Vec3(0), osim.Vec3(0), b, osim.Vec3(0), osim.Vec3(0)))
    c = osim.PointOnLineConstraint(
        m.getGround(), osim.Vec3(*DIRECTION), osim.Vec3(*POINT_ON_LINE), b, osim.Vec3(*POINT_ON_FOLLOWER)
    )
    c.setName("bead_line")
    m.addConstraint(c)
    m.finalizeConnections()
    path = os.path.join(FIXTURE_DIR, MODEL)
    m.printToXML(path)
    with open(path, encoding="utf-8") as f:
        return write_model(MODEL, f.read())


def off_line(model, state):
    """The follower point's distance from the line (m), in ground."""
    model.realizePosition(state)
    bead = model.getBodySet().get("bead")
    p = bead.findStationLocationInGround(state, osim.Vec3(*POINT_ON_FOLLOWER))
    d = [p.get(i) - POINT_ON_LINE[i] for i in range(3)]
    n = sum(x * x for x in DIRECTION) ** 0.5
    u = [x / n for x in DIRECTION]
    along = sum(d[i] * u[i] for i in range(3))
    return sum((d[i] - along * u[i]) ** 2 for i in range(3)) ** 0.5


def main():
    model, state = build()
    errors = []
    columns, rows, _ = integrate_coordinates(
        model, state, DURATION, 1e-8, REPORT_DT, assemble=False, each=lambda s: errors.append(off_line(model, s))
    )
    worst = max(errors)
    log(f"follower point off the line by at most {worst:.3e} m")
    write_fixture(
        "point_on_line.json",
        {
            "opensim_version": osim.GetVersionAndDate(),
            "forward": {"columns": columns, "rows": rows, "off_line_m": worst},
        },
    )


if __name__ == "__main__":
    main()
