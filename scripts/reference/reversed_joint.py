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
from osim_common import FIXTURE_DIR, integrate_coordinates, log, write_fixture

SOURCE = "OpenSim/Simulation/SimbodyEngine/Test/double_pendulum_testReverse.osim"
MODEL = os.path.join("legacy", "double_pendulum_testReverse.osim")
DURATION = 2.0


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
    columns, rows, _ = integrate_coordinates(model, state, DURATION, 1e-8)
    log(f"{SOURCE} -> {MODEL}, reversed_joint.json ({osim.GetVersion()})")
    write_fixture(
        "reversed_joint.json",
        {
            "opensim_version": osim.GetVersionAndDate(),
            "model": MODEL,
            "forward": {"columns": columns, "rows": rows},
        },
    )


if __name__ == "__main__":
    main()
