"""EllipsoidJoint and ScapulothoracicJoint (a child sliding on an ellipsoid as it turns), as OpenSim 4.6 places the
bodies -> tests/fixtures/opensim/surface_joints.json.

Usage: .venv-osim/bin/python scripts/reference/surface_joints.py [opensim-core-dir]   (~10 s)
       (opensim-core-dir: a checkout of github.com/opensim-org/opensim-core, ../opensim-core by default; Apache
       License 2.0)

Models from opensim-core: the thoracoscapular shoulder (OpenSim/Tests/shared/ThoracoscapularShoulderModel.osim:
a ScapulothoracicJoint of four coordinates, winging axis through the origin), the shoulder with PathSprings
(OpenSim/Tests/Wrapping/: an EllipsoidJoint) and the IK test's subject1_abdbonepin (a 3.x document: a
ScapulothoracicJoint whose winging axis is off the origin and turned). Per model and pose (the default and seeded
random ones: every coordinate uniform in its range, within -1.2..1.2 rad or m, locked ones unlocked, then
assembled where the model has body constraints, as a run's poses are): every coordinate's value, every body's origin and rotation in ground, and the moment arm
(GeometryPath.computeMomentArm) of up to 8 of its paths about every coordinate of the surface joint.
"""

import os
import random
import sys

import opensim as osim
from osim_common import REPO_ROOT, body_frames, log, write_fixture

SEED = 4613
N_POSES = 6
LIMIT = 1.2
MODELS = (
    "OpenSim/Tests/shared/ThoracoscapularShoulderModel.osim",
    "OpenSim/Tests/Wrapping/testGeometryPathWrapping_ShoulderWrappingWithPathSprings.osim",
    "Applications/IK/tests/resources/subject1_abdbonepin.osim",
)
SURFACE = ("EllipsoidJoint", "ScapulothoracicJoint")
PATHS = 8
DEFAULT_CORE = os.path.abspath(os.path.join(REPO_ROOT, "..", "opensim-core"))


def paths_of(model):
    """The first PATHS muscles' or PathSprings' names and GeometryPaths."""
    forces = model.getForceSet()
    out = []
    for i in range(forces.getSize()):
        f = forces.get(i)
        for cls in (osim.Muscle, osim.PathSpring, osim.Ligament):
            g = cls.safeDownCast(f)
            if g is not None:
                out.append((f.getName(), g.getGeometryPath()))
                break
    return out[:PATHS]


def record(path, rng):
    model = osim.Model(path)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    coords = [cs.get(i) for i in range(cs.getSize())]
    surface = [c.getName() for c in coords if c.getJoint().getConcreteClassName() in SURFACE]
    forces = paths_of(model)
    poses = []
    for k in range(N_POSES + 1):
        values = {c.getName(): c.getDefaultValue() for c in coords}
        if k > 0:
            values = {c.getName(): rng.uniform(max(c.getRangeMin(), -LIMIT), min(c.getRangeMax(), LIMIT)) for c in coords}
        for c in coords:
            c.setLocked(state, False)
            c.setValue(state, values[c.getName()], False)
        if k > 0 and model.getConstraintSet().getSize() > 0:
            # The body constraints held (Model::assemble, the drawn values its goals): the poses a run passes.
            model.assemble(state)
            values = {c.getName(): c.getValue(state) for c in coords}
        model.realizePosition(state)
        arms = {}
        for name, gp in forces:
            arms[name] = {
                "length": gp.getLength(state),
                "moment_arms": {name: gp.computeMomentArm(state, cs.get(name)) for name in surface},
            }
        poses.append({"label": "default" if k == 0 else f"random {k}", "coordinates": values,
                      "bodies": body_frames(model, state), "paths": arms})
    return {"source": path.split("opensim-core/")[-1] if "opensim-core/" in path else os.path.basename(path),
            "surface_coordinates": surface, "poses": poses}


def main():
    core = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_CORE
    rng = random.Random(SEED)
    out = {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/surface_joints.py", "models": {}}
    for rel in MODELS:
        name = os.path.splitext(os.path.basename(rel))[0]
        log(f"{name}")
        out["models"][name] = record(os.path.join(core, rel), rng)
        out["models"][name]["source"] = rel
    write_fixture("surface_joints.json", out)


if __name__ == "__main__":
    main()
