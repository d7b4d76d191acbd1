"""Forward simulations of gait2392 with Millard2012EquilibriumMuscles -> tests/fixtures/opensim/forward_millard.json.

Usage: .venv-osim/bin/python scripts/reference/forward_millard.py [gait2392_millard2012muscle.osim]   (slow)

OpenSim's own Millard version of gait2392 (../shared/opensim/gait2392_millard2012muscle.osim by default), run
exactly as forward.py runs the Thelen model: the same locks (pelvis, lumbar, subtalar, mtp), the same six
constant-excitation patterns, default pose, zero speeds, activations set to the excitations, fibers
equilibrated by Model.equilibrateMuscles, Manager.integrate to 2 s with OpenSim's default integrator and accuracy,
the free coordinates every 0.01 s. The file is rewritten after each pattern.
"""

import os
import sys

from forward import write_patterns
from osim_common import REPO_ROOT

DEFAULT_MODEL = os.path.abspath(os.path.join(REPO_ROOT, "..", "shared", "opensim", "gait2392_millard2012muscle.osim"))


def main():
    model_path = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_MODEL
    write_patterns(model_path, os.path.basename(model_path), "forward_millard.json",
                   "scripts/reference/forward_millard.py")


if __name__ == "__main__":
    main()
