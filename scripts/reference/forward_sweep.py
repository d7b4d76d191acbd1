"""Forward dynamics of any OpenSim models under one constant excitation of every muscle, as OpenSim 4.6 runs it
-> a JSON file for scripts/forward-sweep.ts, which runs the project's simulation the same way and compares (a
sweep, not a fixture: the models are not shipped).

Usage: .venv-osim/bin/python scripts/reference/forward_sweep.py OUT.json EXCITATION MODEL.osim ...

Per model with muscles: a root joint that floats (on ground, three or more coordinates, a translation among them)
has its coordinates locked (as `run --model --pelvis fixed` holds them); a PrescribedController gives every
muscle the excitation, its activation set to it, fibers equilibrated by Model.equilibrateMuscles; Manager.integrate
(OpenSim's default integrator and accuracy) to 2 s from the default pose at rest. Every coordinate every 0.01 s
(rows kept every 0.1 s) and its mean over the last 0.5 s. A model OpenSim cannot load or run is recorded with its
error.
"""

import sys
import time

import opensim as osim
from osim_common import sweep_models

DURATION = 2.0
REPORT_DT = 0.01
MEAN_WINDOW = 0.5
ROWS_KEPT_EVERY = 10


def floating_root(model, coordinates):
    """The coordinates of the root joints that float: on ground, three or more coordinates, one translating."""
    joints = model.getJointSet()
    out = []
    for i in range(joints.getSize()):
        j = joints.get(i)
        if j.getParentFrame().findBaseFrame().getName() != "ground":
            continue
        names = [j.get_coordinates(k).getName() for k in range(j.numCoordinates())]
        if len(names) >= 3 and any(coordinates.get(n).getMotionType() == 2 for n in names):
            out += names
    return out


def sweep(path, excitation):
    model = osim.Model(path)
    model.finalizeConnections()
    muscles = model.getMuscles()
    if muscles.getSize() == 0:
        return None
    cs = model.getCoordinateSet()
    root = floating_root(model, cs)
    for name in root:
        cs.get(name).set_locked(True)
    controller = osim.PrescribedController()
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        controller.addActuator(m)
        controller.prescribeControlForActuator(m.getName(), osim.Constant(excitation))
    model.addController(controller)
    state = model.initSystem()
    for i in range(muscles.getSize()):
        muscles.get(i).setActivation(state, excitation)
    model.equilibrateMuscles(state)
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    manager = osim.Manager(model)
    state.setTime(0.0)
    manager.initialize(state)
    rows = []
    t0 = time.perf_counter()
    for k in range(1, round(DURATION / REPORT_DT) + 1):
        state = manager.integrate(k * REPORT_DT)
        rows.append([state.getTime()] + [cs.get(c).getValue(state) for c in names])
    window = [r for r in rows if r[0] >= DURATION - MEAN_WINDOW - 1e-9]
    return {
        "root_locked": root,
        "columns": ["time", *names],
        "translational": [c for c in names if cs.get(c).getMotionType() == 2],
        "last_half_second_mean": {c: sum(r[1 + j] for r in window) / len(window) for j, c in enumerate(names)},
        "rows": rows[ROWS_KEPT_EVERY - 1 :: ROWS_KEPT_EVERY],
        "wall_s": time.perf_counter() - t0,
    }


def main():
    if len(sys.argv) < 4:
        sys.exit("usage: forward_sweep.py OUT.json EXCITATION MODEL.osim ...")
    osim.Logger.setLevelString("error")
    excitation = float(sys.argv[2])
    header = {"opensim_version": osim.GetVersion(), "excitation": excitation, "duration_s": DURATION}
    sweep_models(sys.argv[1], header, sys.argv[3:], lambda p: sweep(p, excitation), lambda r: f"{r['wall_s']:.1f} s")


if __name__ == "__main__":
    main()
