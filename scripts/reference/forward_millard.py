"""Forward simulations of gait2392 with Millard2012EquilibriumMuscles -> tests/fixtures/opensim/forward_millard.json.

Usage: .venv-osim/bin/python scripts/reference/forward_millard.py [gait2392_millard2012muscle.osim]   (slow)

OpenSim's own Millard version of gait2392 (../shared/opensim/gait2392_millard2012muscle.osim by default), run
exactly as forward.py runs the Thelen model: the same locks (pelvis, lumbar, subtalar, mtp), the same six
constant-excitation patterns, default pose, zero speeds, activations set to the excitations, fibers
equilibrated by Model.equilibrateMuscles, Manager.integrate to 2 s with OpenSim's default integrator and accuracy,
the free coordinates every 0.01 s. The file is rewritten after each pattern.
"""

import os

import opensim as osim
from forward import DURATION, FREE, LOCKED, PATTERNS, REPORT_DT, run_pattern
from osim_common import REPO_ROOT, load_model, log, write_fixture
import sys

DEFAULT_MODEL = os.path.abspath(os.path.join(REPO_ROOT, "..", "shared", "opensim", "gait2392_millard2012muscle.osim"))


def main():
    model_path = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_MODEL
    model, _ = load_model(model_path)
    settings = {
        "duration_s": DURATION,
        "report_interval_s": REPORT_DT,
        "locked_coordinates": LOCKED,
        "free_coordinates": FREE,
        "initial_pose": "model defaults, zero speeds",
        "initial_activation": "set to the excitation (0 for unnamed muscles), as clamped by OpenSim",
        "initial_fibers": "Model.equilibrateMuscles",
        "controller": "PrescribedController, Constant excitation for every muscle (0 unless named)",
        "integrator": "OpenSim 4.6 Manager default: SimTK RungeKuttaMersonIntegrator",
        "integrator_method_enum": osim.Manager(model).getIntegratorMethod(),
        "integrator_accuracy": "not set: Simbody's default 1e-3",
        "integration": "Manager.integrate(k * 0.01) for k = 1..200, from one Manager.initialize",
        "gravity": [model.getGravity().get(i) for i in range(3)],
    }
    out = {"opensim_version": osim.GetVersion(), "model": os.path.basename(model_path),
           "generator": "scripts/reference/forward_millard.py", "settings": settings, "patterns": []}
    for name, excitations in PATTERNS:
        log(f"pattern {name}: {excitations}")
        result = run_pattern(model_path, name, excitations)
        mean = result["last_half_second_mean"]
        log(f"pattern {name}: wall {result['wall_s']:.1f} s, mean knee_r {mean['knee_angle_r']:.4f} rad, "
            f"ankle_r {mean['ankle_angle_r']:.4f} rad, hip_flexion_r {mean['hip_flexion_r']:.4f} rad")
        out["patterns"].append(result)
        write_fixture("forward_millard.json", out)


if __name__ == "__main__":
    main()
