"""A model started in deep contact, as OpenSim 4.6 runs it -> tests/fixtures/opensim/deep_contact.json.

Usage: .venv-osim/bin/python scripts/reference/deep_contact.py [opensim-core-dir]   (~2 s)
       (opensim-core-dir: a checkout of github.com/opensim-org/opensim-core, ../opensim-core by default)

Moco's running model (OpenSim/Moco/Test/subject_20dof18musc_running.osim, Apache License 2.0; copied unchanged to
tests/fixtures/opensim/contact/): from its default pose its feet's SmoothSphereHalfSpaceForce spheres stand deep
in the floor, so the body springs up. Muscles at 0 excitation (activation 0, fibers equilibrated), zero speeds,
OpenSim's Manager (Runge-Kutta-Merson) at accuracy 1e-7 for 20 ms, every coordinate every 2 ms.
"""

import os
import shutil
import sys

import opensim as osim
from osim_common import FIXTURE_DIR, REPO_ROOT, integrate_coordinates, log, write_fixture

SOURCE = "OpenSim/Moco/Test/subject_20dof18musc_running.osim"
MODEL = os.path.join(FIXTURE_DIR, "contact", "subject_20dof18musc_running.osim")
DEFAULT_CORE = os.path.abspath(os.path.join(REPO_ROOT, "..", "opensim-core"))
DURATION = 0.02
REPORT_DT = 0.002
ACCURACY = 1e-7


def main():
    core = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_CORE
    shutil.copyfile(os.path.join(core, SOURCE), MODEL)
    osim.Logger.setLevelString("error")
    model = osim.Model(MODEL)
    controller = osim.PrescribedController()
    muscles = model.getMuscles()
    for i in range(muscles.getSize()):
        controller.addActuator(muscles.get(i))
        controller.prescribeControlForActuator(muscles.get(i).getName(), osim.Constant(0.0))
    model.addController(controller)
    state = model.initSystem()
    for i in range(muscles.getSize()):
        muscles.get(i).setActivation(state, 0.0)
    model.equilibrateMuscles(state)
    # The default state as it is (its couplers hold there): no assembly.
    columns, rows, _ = integrate_coordinates(model, state, DURATION, ACCURACY, REPORT_DT, assemble=False)
    names = columns[1:]
    write_fixture("deep_contact.json", {
        "opensim_version": osim.GetVersion(), "generator": "scripts/reference/deep_contact.py",
        "model": os.path.basename(MODEL), "source": SOURCE, "accuracy": ACCURACY,
        "columns": columns, "rows": rows,
    })
    log(f"{os.path.basename(MODEL)}: {len(rows)} rows, pelvis_ty {rows[0][names.index('pelvis_ty') + 1]:.4f} -> "
        f"{rows[-1][names.index('pelvis_ty') + 1]:.4f} m")


if __name__ == "__main__":
    main()
