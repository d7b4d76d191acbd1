"""Muscle path geometry of gait2392 as OpenSim 4.6 computes it -> tests/fixtures/opensim/geometry.json.

Usage: .venv-osim/bin/python scripts/reference/geometry.py [model.osim]

For every pose: all coordinate values, and for all 92 muscles the MTU path length (GeometryPath.getLength), the
moment arms (GeometryPath.computeMomentArm) about the leg coordinates of the muscle's own side (the lumbar ones
for the 6 trunk muscles), and the active path points in ground (GeometryPath.getCurrentPath).
Poses: default; each leg coordinate (both legs at once) and each lumbar coordinate at its min and at its max,
and BEYOND seconds of a radian past each (OpenSim's forward dynamics has no joint limits, and its
MovingPathPoints then read their coordinate clamped to its range);
both knees, then both hips, 0.01 rad either side of every ConditionalPathPoint range bound; seeded random poses
uniform in the coordinate ranges (all leg and lumbar coordinates). Pelvis coordinates stay at their defaults.
"""

import random

import opensim as osim
from osim_common import (
    LEG_COORDINATES,
    LUMBAR_COORDINATES,
    SIDES,
    coordinate_ranges,
    default_pose,
    leg_coordinate_names,
    load_model,
    log,
    model_path_from_argv,
    muscle_coordinates,
    set_pose,
    write_fixture,
)

SEED = 2392
N_RANDOM = 12
# Offset either side of a ConditionalPathPoint bound: far from the bound in floating point, close in geometry.
STRADDLE = 0.01
# Central-difference step for the moment-arm check (rad), done at every pose within the ranges.
FD_STEP = 1e-6
# How far past a range bound the beyond-range poses go (rad).
BEYOND = 0.2


def conditional_bounds(model):
    """{coordinate without side suffix: sorted ConditionalPathPoint range bounds inside the coordinate range}."""
    ranges = coordinate_ranges(model)
    bounds = {}
    muscles = model.getMuscles()
    for i in range(muscles.getSize()):
        pps = muscles.get(i).getGeometryPath().getPathPointSet()
        for j in range(pps.getSize()):
            cp = osim.ConditionalPathPoint.safeDownCast(pps.get(j))
            if cp is None:
                continue
            coord = cp.getCoordinate().getName()
            lo, hi = ranges[coord]
            base = coord.rsplit("_", 1)[0]
            for b in (cp.get_range(0), cp.get_range(1)):
                if lo < b < hi:
                    bounds.setdefault(base, set()).add(b)
    return {k: sorted(v) for k, v in bounds.items()}


def build_poses(model):
    ranges = coordinate_ranges(model)
    default = default_pose(model)
    varied = [c for side in SIDES for c in leg_coordinate_names(side)] + list(LUMBAR_COORDINATES)
    poses = [("default", dict(default))]
    # A leg muscle depends only on its own leg's coordinates (pelvis fixed) and a trunk muscle only on the lumbar
    # ones, so one pose moves the same coordinate of both legs: each muscle still sees one coordinate at its
    # bound and the others at default, in half the poses (the file stays near 2 MB).
    for c in [*LEG_COORDINATES, *LUMBAR_COORDINATES]:
        names = [c] if c in LUMBAR_COORDINATES else [f"{c}_{side}" for side in SIDES]
        for label, bound in (("min", 0), ("max", 1)):
            pose = dict(default)
            for n in names:
                pose[n] = ranges[n][bound]
            poses.append((f"{c}={label}", pose))
        for label, bound, sign in (("below", 0, -1), ("above", 1, 1)):
            pose = dict(default)
            for n in names:
                pose[n] = ranges[n][bound] + sign * BEYOND
            poses.append((f"{c}={label}", pose))
    # Conditional points switch on the knee (and hip flexion for iliacus/psoas): set both sides at once, since
    # each muscle only depends on its own side.
    for base, values in sorted(conditional_bounds(model).items()):
        for b in values:
            for offset in (-STRADDLE, STRADDLE):
                pose = dict(default)
                for side in SIDES:
                    pose[f"{base}_{side}"] = b + offset
                poses.append((f"{base}={b:+.6f}{offset:+.2f}", pose))
    rng = random.Random(SEED)
    for k in range(N_RANDOM):
        pose = dict(default)
        for c in varied:
            pose[c] = rng.uniform(*ranges[c])
        poses.append((f"random{k}", pose))
    return poses


def vec3(v):
    return [v.get(0), v.get(1), v.get(2)]


def measure(model, state, muscle_names, coords):
    model.realizePosition(state)
    cs = model.getCoordinateSet()
    muscles = model.getMuscles()
    out = {}
    for name in muscle_names:
        path = muscles.get(name).getGeometryPath()
        current = path.getCurrentPath(state)
        out[name] = {
            "length": path.getLength(state),
            "moment_arms": {c: path.computeMomentArm(state, cs.get(c)) for c in coords[name]},
            "points": [vec3(current.get(k).getLocationInGround(state)) for k in range(current.getSize())],
        }
    return out


def lengths_and_counts(model, state, muscle_names):
    model.realizePosition(state)
    muscles = model.getMuscles()
    res = {}
    for name in muscle_names:
        path = muscles.get(name).getGeometryPath()
        res[name] = (path.getLength(state), path.getCurrentPath(state).getSize())
    return res


def check_moment_arms(model, state, poses, muscle_names, coords, results):
    """Compare computeMomentArm with -dL/dq by central difference; skip steps that switch a conditional point."""
    ranges = coordinate_ranges(model)
    worst = (0.0, None)
    n = 0
    skipped = 0
    # -dL/dq is taken inward at a bound, so the beyond-range poses are left out of this check.
    checked = [i for i, (label, _) in enumerate(poses) if not label.endswith(("=below", "=above"))]
    for i in checked:
        label, pose = poses[i]
        all_coords = sorted({c for m in muscle_names for c in coords[m]})
        for c in all_coords:
            # Central difference, one-sided (inward) at a range bound: the knee splines (MovingPathPoints, tibia
            # translation) have a kink at their end knots, which are the knee's range bounds.
            lo, hi = ranges[c]
            plus = dict(pose)
            plus[c] = min(pose[c] + FD_STEP, hi)
            minus = dict(pose)
            minus[c] = max(pose[c] - FD_STEP, lo)
            dq = plus[c] - minus[c]
            set_pose(model, state, plus)
            lp = lengths_and_counts(model, state, muscle_names)
            set_pose(model, state, minus)
            lm = lengths_and_counts(model, state, muscle_names)
            for m in muscle_names:
                if c not in coords[m]:
                    continue
                if lp[m][1] != lm[m][1]:
                    skipped += 1
                    continue
                fd = -(lp[m][0] - lm[m][0]) / dq
                ma = results[i]["muscles"][m]["moment_arms"][c]
                err = abs(fd - ma)
                n += 1
                if err > worst[0]:
                    worst = (err, (label, m, c, ma, fd))
    set_pose(model, state, poses[0][1])
    return {
        "poses": len(checked),
        "step_rad": FD_STEP,
        "comparisons": n,
        "skipped_conditional_switch": skipped,
        "worst_abs_error_m": worst[0],
        "worst_case": None
        if worst[1] is None
        else dict(zip(("pose", "muscle", "coordinate", "moment_arm", "minus_dL_dq"), worst[1])),
    }


def main():
    model_path = model_path_from_argv()
    model, state = load_model(model_path)
    muscles = model.getMuscles()
    muscle_names = [muscles.get(i).getName() for i in range(muscles.getSize())]
    coords = {m: muscle_coordinates(m) for m in muscle_names}
    poses = build_poses(model)
    log(f"{len(poses)} poses, {len(muscle_names)} muscles")
    results = []
    for k, (label, pose) in enumerate(poses):
        set_pose(model, state, pose)
        muscles_out = measure(model, state, muscle_names, coords)
        results.append({"label": label, "coordinates": dict(pose), "muscles": muscles_out})
        log(f"pose {k + 1}/{len(poses)} {label}")
    check = check_moment_arms(model, state, poses, muscle_names, coords, results)
    log(
        f"moment arm vs -dL/dq: {check['comparisons']} comparisons at {check['poses']} poses, "
        f"{check['skipped_conditional_switch']} skipped (conditional point switched), "
        f"worst |error| {check['worst_abs_error_m']:.3e} m: {check['worst_case']}"
    )
    write_fixture(
        "geometry.json",
        {
            "opensim_version": osim.GetVersion(),
            "model": "gait2392_thelen2003muscle.osim",
            "generator": "scripts/reference/geometry.py",
            "seed": SEED,
            "moment_arm_check": check,
            "poses": results,
        },
    )


if __name__ == "__main__":
    main()
