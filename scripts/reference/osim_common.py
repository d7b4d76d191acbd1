"""Shared helpers for the OpenSim 4.6 reference scripts (run with .venv-osim/bin/python).

The scripts read the gait2392 model from outside the repository (../shared/opensim relative to the repo root
by default) and write JSON fixtures into tests/fixtures/opensim/. Tests never run OpenSim; they read the JSON.
"""

import json
import math
import os
import sys

import opensim as osim

REPO_ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEFAULT_MODEL = os.path.abspath(
    os.path.join(REPO_ROOT, "..", "shared", "opensim", "gait2392_thelen2003muscle.osim")
)
FIXTURE_DIR = os.path.join(REPO_ROOT, "tests", "fixtures", "opensim")

SIDES = ("r", "l")
# The leg coordinates of one side, suffixed _r or _l (gait2392 .osim CoordinateSet).
LEG_COORDINATES = (
    "hip_flexion",
    "hip_adduction",
    "hip_rotation",
    "knee_angle",
    "ankle_angle",
    "subtalar_angle",
    "mtp_angle",
)
LUMBAR_COORDINATES = ("lumbar_extension", "lumbar_bending", "lumbar_rotation")
# The 6 trunk muscles of gait2392 (pelvis to torso); every other muscle is a leg muscle of its suffix's side.
TRUNK_MUSCLE_PREFIXES = ("ercspn", "intobl", "extobl")


def log(*args):
    print(*args, file=sys.stderr, flush=True)


def model_path_from_argv():
    return os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_MODEL


def load_model(path):
    """Load the model quietly (it warns about every missing .vtp mesh) and build its system."""
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    state = model.initSystem()
    return model, state


def leg_coordinate_names(side):
    return [f"{c}_{side}" for c in LEG_COORDINATES]


def is_trunk_muscle(name):
    return name.split("_")[0] in TRUNK_MUSCLE_PREFIXES


def muscle_coordinates(name):
    """The coordinates whose moment arms the fixtures record for a muscle: its own leg's, or the lumbar ones."""
    if is_trunk_muscle(name):
        return list(LUMBAR_COORDINATES)
    side = name.rsplit("_", 1)[1]
    assert side in SIDES, name
    return leg_coordinate_names(side)


def coordinate_ranges(model):
    cs = model.getCoordinateSet()
    return {
        cs.get(i).getName(): (cs.get(i).getRangeMin(), cs.get(i).getRangeMax()) for i in range(cs.getSize())
    }


def default_pose(model):
    cs = model.getCoordinateSet()
    return {cs.get(i).getName(): cs.get(i).getDefaultValue() for i in range(cs.getSize())}


def set_pose(model, state, pose):
    """Set every coordinate value (no constraint enforcement: gait2392 has no kinematic constraints), zero speeds."""
    cs = model.getCoordinateSet()
    for name, value in pose.items():
        cs.get(name).setValue(state, value, False)
    for i in range(cs.getSize()):
        cs.get(i).setSpeedValue(state, 0.0)


def write_fixture(filename, data):
    os.makedirs(FIXTURE_DIR, exist_ok=True)
    path = os.path.join(FIXTURE_DIR, filename)
    with open(path, "w") as f:
        # Compact separators keep the files small; repr of floats keeps full double precision.
        json.dump(data, f, separators=(",", ":"), allow_nan=False)
        f.write("\n")
    log(f"wrote {path} ({os.path.getsize(path) / 1e6:.2f} MB)")
    return path


def random_pose(rng, ranges, default):
    """Leg and lumbar coordinates uniform in their ranges, the pelvis at its default."""
    pose = dict(default)
    for c in [c for s in SIDES for c in leg_coordinate_names(s)] + list(LUMBAR_COORDINATES):
        pose[c] = rng.uniform(*ranges[c])
    return pose


def bisect_increasing(f, target, lo, hi, iterations=200):
    """x in [lo, hi] with f(x) = target for an increasing f (the tendon curves, to pick a state by its force)."""
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if f(mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def fiber_for_along_tendon(along, height):
    """Fixed-width pennation: the fiber whose projection on the tendon is `along` (None if not positive)."""
    if along <= 0:
        return None
    return math.sqrt(along * along + height * height)


def finite_or_none(x):
    """JSON has no infinity: OpenSim's unbounded controls become null."""
    return x if math.isfinite(x) else None


def frame(name, parent, translation, orientation):
    """A PhysicalOffsetFrame element (translation and orientation as strings of three numbers)."""
    return f"""
            <PhysicalOffsetFrame name="{name}">
              <socket_parent>{parent}</socket_parent>
              <translation>{translation}</translation>
              <orientation>{orientation}</orientation>
            </PhysicalOffsetFrame>"""


def coordinate(name, default, lo, hi):
    """A Coordinate element: its default value and range, neither clamped nor locked."""
    return f"""
            <Coordinate name="{name}">
              <default_value>{default}</default_value>
              <range>{lo} {hi}</range>
              <clamped>false</clamped>
              <locked>false</locked>
            </Coordinate>"""


LINEAR = '<LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>'
CONST0 = '<Constant name="function"><value>0</value></Constant>'


def axis(name, coords, direction, function):
    """A TransformAxis element of a SpatialTransform: its coordinates, direction and function."""
    return f"""
            <TransformAxis name="{name}">
              <coordinates>{coords}</coordinates>
              <axis>{direction}</axis>
              {function}
            </TransformAxis>"""


def unit_body(name, components="", inertia="0.01 0.01 0.01 0 0 0"):
    """A 1 kg Body element, its centre of mass 0.1 m below its origin, with the given inertia and <components>."""
    return f"""
        <Body name="{name}">
          <mass>1</mass>
          <mass_center>0 -0.1 0</mass_center>
          <inertia>{inertia}</inertia>{components}
        </Body>"""


def body_frames(model, state):
    """Every body's origin and rotation (row-major) in ground at a state realized to position."""
    out = {}
    for i in range(model.getBodySet().getSize()):
        b = model.getBodySet().get(i)
        t = b.getTransformInGround(state)
        p, r = t.p(), t.R()
        out[b.getName()] = {
            "origin": [p.get(j) for j in range(3)],
            "rotation": [r.get(a, c) for a in range(3) for c in range(3)],
        }
    return out


def free_coordinates(prefix):
    """A FreeJoint's six Coordinate elements, <prefix>_rx ... <prefix>_tz, at 0 within -10..10."""
    return "".join(
        f'<Coordinate name="{prefix}_{a}"><default_value>0</default_value><range>-10 10</range></Coordinate>'
        for a in ("rx", "ry", "rz", "tx", "ty", "tz"))


def contact_parameters(force, geometry, stiffness, dissipation, static, dynamic, viscous):
    """One <force>::ContactParameters element of a contact force (its values as written), on its own lines."""
    return f"""
          <{force}::ContactParameters>
            <geometry>{geometry}</geometry><stiffness>{stiffness}</stiffness><dissipation>{dissipation}</dissipation>
            <static_friction>{static}</static_friction><dynamic_friction>{dynamic}</dynamic_friction><viscous_friction>{viscous}</viscous_friction>
          </{force}::ContactParameters>"""


def write_model(filename, xml):
    """Writes a model the script made into the fixture folder and loads it (quietly) with its system built."""
    path = os.path.join(FIXTURE_DIR, filename)
    with open(path, "w", encoding="utf-8") as f:
        f.write(xml)
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    return model, model.initSystem()



def coordinates(model):
    """The model's coordinates in its CoordinateSet's order."""
    cs = model.getCoordinateSet()
    return [cs.get(i) for i in range(cs.getSize())]


def bodies_at(model, state):
    """Every body's pose (origin, rotation row-major) and velocity (origin's, angular) in ground."""
    out = {}
    bs = model.getBodySet()
    for i in range(bs.getSize()):
        b = bs.get(i)
        x = b.getTransformInGround(state)
        r = x.R()
        p = x.p()
        v = b.getVelocityInGround(state)
        out[b.getName()] = {
            "p": [p.get(k) for k in range(3)],
            "R": [r.get(a, c) for a in range(3) for c in range(3)],
            "w": [v.get(0).get(k) for k in range(3)],
            "v": [v.get(1).get(k) for k in range(3)],
        }
    return out


def record_values(force, state):
    """A force's getRecordValues by its getRecordLabels."""
    labels = force.getRecordLabels()
    values = force.getRecordValues(state)
    return {labels.get(k): values.get(k) for k in range(labels.getSize())}


def set_state(model, state, q, u):
    """Every coordinate's value (no assembly) and speed from q and u by name, then realized to dynamics."""
    for c in coordinates(model):
        c.setValue(state, q[c.getName()], False)
    for c in coordinates(model):
        c.setSpeedValue(state, u[c.getName()])
    model.realizeDynamics(state)


def integrate_coordinates(model, state, duration, accuracy, report_dt=0.01, assemble=True, each=None):
    """Assembles the state (unless told not to) and integrates it with OpenSim's Manager (Runge-Kutta-Merson) at the
    accuracy from t = 0, every coordinate every report_dt s (each(state) called at every sample, the first too):
    the columns (time, then the coordinates), the rows and the final state."""
    if assemble:
        model.assemble(state)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(accuracy)
    state.setTime(0.0)
    manager.initialize(state)
    names = [c.getName() for c in coordinates(model)]
    rows = [[0.0] + [c.getValue(state) for c in coordinates(model)]]
    if each is not None:
        each(state)
    for k in range(1, int(round(duration / report_dt)) + 1):
        state = manager.integrate(k * report_dt)
        rows.append([state.getTime()] + [c.getValue(state) for c in coordinates(model)])
        if each is not None:
            each(state)
    return ["time"] + names, rows, state


def set_muscle_control(model, muscle, state, control):
    """A muscle's one control (its excitation) into the model's controls, realized to velocity first."""
    model.realizeVelocity(state)
    controls = model.updControls(state)
    muscle.setControls(osim.Vector(1, control), controls)
    model.setControls(state, controls)


def sweep_models(out_path, header, paths, sweep, summary):
    """A sweep over model files (geometry_sweep.py, forward_sweep.py): `sweep(path)` per file, its result (or None to
    leave the model out) under the file's name in header["models"], OpenSim's own refusal recorded as its error;
    `summary(result)` is logged per model; the whole written as JSON to out_path."""
    models = header.setdefault("models", {})
    for path in paths:
        name = os.path.basename(path)
        try:
            result = sweep(path)
        except Exception as e:  # OpenSim's own refusal, recorded
            models[name] = {"error": str(e).splitlines()[0][:300]}
            log(f"{name}: OpenSim error")
            continue
        if result is None:
            continue
        models[name] = result
        log(f"{name}: {summary(result)}")
    with open(out_path, "w") as f:
        json.dump(header, f)
