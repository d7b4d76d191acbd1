"""OpenSim 4.6 reading and posing the walking trial (public/motion/subject01_walk1_ik.mot) -> motion.json.

What OpenSim's Storage makes of the file (its unit, rows, labels), the coordinates at a set of times as
Storage::getDataAtTime interpolates them after SimbodyEngine::convertDegreesToRadians, and the pose OpenSim
gives gait2392's bodies there (every body's origin and rotation in ground, realizePosition). The project's
reader, mapping and kinematic player are compared with it in tests/opensim/motion.test.ts.

    .venv-osim/bin/python scripts/reference/motion.py [path/to/gait2392_thelen2003muscle.osim]   # ~2 s
"""

import os

import opensim as osim

from osim_common import REPO_ROOT, load_model, log, model_path_from_argv, set_pose, write_fixture

MOTION = os.path.join(REPO_ROOT, "public", "motion", "subject01_walk1_ik.mot")
# On rows (0.5, 0.517, 4.0), between rows, and outside the file's span (held at its ends by getDataAtTime).
TIMES = [0.5, 0.517, 0.525, 0.9, 1.0, 1.2345, 1.6, 2.0, 2.25, 2.5, 2.9, 3.3, 3.75, 3.99, 4.0]


def main():
    model_path = model_path_from_argv()
    model, state = load_model(model_path)
    storage = osim.Storage(MOTION)
    in_degrees = storage.isInDegrees()
    labels = [storage.getColumnLabels().get(i) for i in range(storage.getColumnLabels().getSize())]
    rows = storage.getSize()
    first, last = storage.getFirstTime(), storage.getLastTime()
    if in_degrees:
        model.getSimbodyEngine().convertDegreesToRadians(storage)
    cs = model.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    samples = []
    for t in TIMES:
        values = {}
        for name in names:
            column = storage.getStateIndex(name)
            v = osim.Vector(storage.getSmallestNumberOfStates(), 0.0)
            storage.getDataAtTime(t, storage.getSmallestNumberOfStates(), v)
            values[name] = v.get(column)
        set_pose(model, state, values)
        model.realizePosition(state)
        bodies = {}
        for i in range(model.getBodySet().getSize()):
            body = model.getBodySet().get(i)
            x = body.getTransformInGround(state)
            p = x.p()
            r = x.R()
            bodies[body.getName()] = {
                "position": [p.get(k) for k in range(3)],
                "rotation": [r.get(a, b) for a in range(3) for b in range(3)],
            }
        samples.append({"time": t, "coordinates": values, "bodies": bodies})
    log(f"{rows} rows, {len(labels)} labels, inDegrees {in_degrees}, {first}..{last} s")
    write_fixture(
        "motion.json",
        {
            "opensim_version": osim.GetVersion(),
            "model": os.path.basename(model_path),
            "motion": os.path.relpath(MOTION, REPO_ROOT),
            "generator": "scripts/reference/motion.py",
            "in_degrees": bool(in_degrees),
            "rows": rows,
            "labels": labels,
            "first_time": first,
            "last_time": last,
            "samples": samples,
        },
    )


if __name__ == "__main__":
    main()
