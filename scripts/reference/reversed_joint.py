"""OpenSim 4.6's forward dynamics of a double pendulum whose second PinJoint is reversed (an OpenSim 2.x document,
<reverse>true</reverse>, which Joint.cpp converts by swapping the joint's parent and child frames)
-> tests/fixtures/opensim/legacy/double_pendulum_testReverse.osim (the document, its XML comments left out) and
   tests/fixtures/opensim/reversed_joint.json.

Usage: .venv-osim/bin/python scripts/reference/reversed_joint.py [opensim-core-dir]   (~1 s)
       (default ../opensim-core; the model is its OpenSim/Simulation/SimbodyEngine/Test/double_pendulum_testReverse.osim,
       Apache 2.0)

From its default pose at rest it swings under gravity for 2 s (integrator accuracy 1e-8): its coordinates every
0.01 s.
"""

import os
import sys

import opensim as osim
from legacy import without_comments
from osim_common import FIXTURE_DIR, log, write_fixture

SOURCE = "OpenSim/Simulation/SimbodyEngine/Test/double_pendulum_testReverse.osim"
MODEL = os.path.join("legacy", "double_pendulum_testReverse.osim")
DURATION = 2.0
REPORT_DT = 0.01


def main():
    core = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join("..", "opensim-core"))
    with open(os.path.join(core, SOURCE), encoding="utf-8") as f:
        xml = without_comments(f.read())
    path = os.path.join(FIXTURE_DIR, MODEL)
    with open(path, "w", encoding="utf-8") as f:
        f.write(xml)
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(1e-8)
    manager.initialize(state)
    rows = []
    for k in range(round(DURATION / REPORT_DT) + 1):
        t = k * REPORT_DT
        if k > 0:
            state = manager.integrate(t)
        rows.append([t] + [cs.get(i).getValue(state) for i in range(cs.getSize())])
    log(f"{SOURCE} -> {MODEL}, reversed_joint.json ({osim.GetVersion()})")
    write_fixture(
        "reversed_joint.json",
        {
            "opensim_version": osim.GetVersionAndDate(),
            "model": MODEL,
            "forward": {"columns": ["time"] + names, "rows": rows},
        },
    )


if __name__ == "__main__":
    main()
