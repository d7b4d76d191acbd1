"""Muscle path geometry of any OpenSim models, as OpenSim 4.6 computes it -> a JSON file for
scripts/geometry-sweep.ts, which compares the project's geometry with it (a sweep, not a fixture: the models are
not shipped; OpenSim's distribution has some 130 .osim files, github.com/opensim-org/opensim-core).

Usage: .venv-osim/bin/python scripts/reference/geometry_sweep.py OUT.json MODEL.osim ...

Per model with muscles (a model whose muscles are all disabled is left out): the default pose, then POSES seeded random poses (every unlocked independent coordinate
uniform in its range, or default +-0.5 where the range is unbounded or wider than 20; the model then assembled,
so couplers set the dependent ones); at each, every independent coordinate's value and per muscle the MTU length
(GeometryPath.getLength; a muscle whose appliesForce is false left out) and the moment arm (GeometryPath.computeMomentArm, which unlocks a locked coordinate
for it) about every independent coordinate where it is not zero. A model OpenSim cannot load is recorded with
its error.
"""

import math
import random
import sys

import opensim as osim
from osim_common import sweep_models

SEED = 46
POSES = 5
# A moment arm below this (m) is recorded as zero (left out).
ZERO_ARM = 1e-12
# A range wider than this (rad or m) is no range to sample; default +-HALF_SPAN is sampled instead.
WIDEST_RANGE = 20.0
HALF_SPAN = 0.5


def sweep(path):
    model = osim.Model(path)
    state = model.initSystem()
    muscles = model.getMuscles()
    if not any(muscles.get(i).get_appliesForce() for i in range(muscles.getSize())):
        return None
    cs = model.getCoordinateSet()
    coordinates = [cs.get(i) for i in range(cs.getSize())]
    independent = [c for c in coordinates if not c.isDependent(state)]
    free = [c for c in independent if not c.getLocked(state)]
    rng = random.Random(SEED)
    poses = []
    for p in range(POSES + 1):
        if p > 0:
            for c in free:
                lo, hi = c.getRangeMin(), c.getRangeMax()
                if not (math.isfinite(lo) and math.isfinite(hi)) or hi - lo > WIDEST_RANGE:
                    lo, hi = c.getDefaultValue() - HALF_SPAN, c.getDefaultValue() + HALF_SPAN
                c.setValue(state, rng.uniform(lo, hi), False)
            model.assemble(state)
        model.realizePosition(state)
        entry = {"coordinates": {c.getName(): c.getValue(state) for c in independent}, "muscles": {}}
        for i in range(muscles.getSize()):
            muscle = muscles.get(i)
            if not muscle.get_appliesForce():
                continue  # a disabled muscle adds nothing to the dynamics (the project reads past it)
            geometry = muscle.getGeometryPath()
            arms = {}
            for c in independent:
                r = geometry.computeMomentArm(state, c)
                if abs(r) > ZERO_ARM:
                    arms[c.getName()] = r
            entry["muscles"][muscle.getName()] = {"length": geometry.getLength(state), "moment_arms": arms}
        poses.append(entry)
    return {"muscles": len(poses[0]["muscles"]), "poses": poses}


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: geometry_sweep.py OUT.json MODEL.osim ...")
    osim.Logger.setLevelString("error")
    header = {"opensim_version": osim.GetVersion(), "seed": SEED}
    sweep_models(sys.argv[1], header, sys.argv[2:], sweep, lambda r: f"{r['muscles']} muscles")


if __name__ == "__main__":
    main()
