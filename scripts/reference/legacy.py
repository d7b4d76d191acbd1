"""OpenSim's own conversion of older .osim documents (2.x, 3.x, 4.0 development) to 4.6
-> tests/fixtures/opensim/legacy/<name>.osim (the old document, its XML comments left out) and
   tests/fixtures/opensim/legacy/<name>.opensim46.osim (the same model as OpenSim 4.6 reads it and writes it back).

Usage: .venv-osim/bin/python scripts/reference/legacy.py [opensim-core-dir]
       (default ../opensim-core, a checkout of github.com/opensim-org/opensim-core; its test models are Apache 2.0)

The tests parse both and require the same model (src/model/osim/upgrade.ts brings the old one to 4.6's shape).
Models, each for what its old document holds:
- leg6dof9musc (Version 20303): joints inside bodies, separate inertia components, a planar root, MovingPathPoints
  of MultiplierFunctions, ConditionalPathPoints, bone meshes under VisibleObject;
- arm26 (20303): wrap cylinders and an ellipsoid on bodies and the ground, PathWraps with ranges;
- double_pendulum (30501): OpenSim 4.0 development connectors, location_in_child, mesh transforms;
- MovingPathPointMomentArmTest (30000): a joint without a name, moving points on a CustomJoint;
- subject_walk_armless_18musc (30000): a <defaults> section of Millard muscles the muscles take values from;
- arm26_10901 (10901, the oldest Version OpenSim 4.6 reads): OpenSim 1.9's SimbodyEngine layout, 2.x's;
- Pendulum (10905): a 1.9 pin joint of a CustomJoint's TransformAxis layout.
"""

import os
import re
import sys

import opensim as osim
from osim_common import FIXTURE_DIR, log

MODELS = (
    ("Applications/CMC/tests/resources/leg6dof9musc.osim", "leg6dof9musc"),
    ("OpenSim/Tests/shared/arm26.osim", "arm26"),
    ("OpenSim/Simulation/Test/double_pendulum.osim", "double_pendulum"),
    ("OpenSim/Simulation/Test/MovingPathPointMomentArmTest.osim", "MovingPathPointMomentArmTest"),
    ("OpenSim/Moco/Test/subject_walk_armless_18musc.osim", "subject_walk_armless_18musc"),
    ("OpenSim/Simulation/Test/arm26.osim", "arm26_10901"),
    ("OpenSim/Tools/Test/Pendulum.osim", "Pendulum"),
)
OUT = os.path.join(FIXTURE_DIR, "legacy")


def without_comments(xml):
    """The document without its XML comments: they are most of an OpenSim file and no part of its model."""
    return re.sub(r"[ \t]*<!--.*?-->[ \t]*\r?\n?", "", xml, flags=re.S)


def main():
    core = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join("..", "opensim-core"))
    os.makedirs(OUT, exist_ok=True)
    osim.Logger.setLevelString("error")
    for source, name in MODELS:
        with open(os.path.join(core, source), encoding="utf-8") as f:
            xml = f.read()
        old = os.path.join(OUT, f"{name}.osim")
        with open(old, "w", encoding="utf-8") as f:
            f.write(without_comments(xml))
        model = osim.Model(old)
        model.initSystem()
        new = os.path.join(OUT, f"{name}.opensim46.osim")
        model.printToXML(new)
        with open(new, encoding="utf-8") as f:
            printed = f.read()
        with open(new, "w", encoding="utf-8") as f:
            f.write(without_comments(printed))
        log(f"{source} -> {name}.osim, {name}.opensim46.osim ({osim.GetVersion()})")


if __name__ == "__main__":
    main()
