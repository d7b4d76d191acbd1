"""OpenSim 4.6 static optimisation of gait2392 at held poses -> tests/fixtures/opensim/static_optimization.json.

Usage: .venv-osim/bin/python scripts/reference/static_optimization.py [model.osim]     (~20 s)

For each pose: the model with the pelvis (6), both subtalar and both mtp coordinates locked (the ragdoll's
pelvis is fixed and its foot is one rigid body), so the 13 free coordinates are hip flexion, adduction and
rotation, knee and ankle of each leg and the 3 lumbar ones. An AnalyzeTool runs OpenSim's StaticOptimization
analysis (activation exponent 2, use_muscle_physiology true, the model's own force set, i.e. the 92 muscles
and no reserve actuators) over a constant motion: every coordinate held at the pose for 0.2 s (21 rows, so
OpenSim's GCV splines give zero speeds and accelerations), analysed from 0 to 0.1 s. Every recorded time gives
the same activations; the file keeps the first row and the largest difference of the others from it.

Recorded besides the activations, to check the pieces of the comparison separately:
- `optimal_force`: force / activation per muscle, i.e. OpenSim's fOpt = calcInextensibleTendonActiveFiberForce
  at activation 1 (a rigid tendon at its slack length, no passive fiber force: the analysis overrides each
  muscle's force with activation * fOpt);
- `hold_torques`: the generalized forces that hold the pose against gravity alone (InverseDynamicsSolver on
  a copy of the model whose muscles apply no force, zero speeds and accelerations), for the free coordinates;
- `settings.control_bounds`: each muscle's getMinControl/getMaxControl, the optimiser's bounds;
- `muscle_torques`: sum over muscles of moment arm (GeometryPath.computeMomentArm) times the recorded force,
  per free coordinate: OpenSim's solution meets hold_torques to within `max_torque_mismatch`.
"""

import math
import os
import tempfile

import opensim as osim
from osim_common import SIDES, log, model_path_from_argv, write_fixture

LOCKED = [
    "pelvis_tilt",
    "pelvis_list",
    "pelvis_rotation",
    "pelvis_tx",
    "pelvis_ty",
    "pelvis_tz",
    *[f"{c}_{s}" for c in ("subtalar_angle", "mtp_angle") for s in SIDES],
]
FREE = [
    *[f"{c}_{s}" for s in SIDES for c in ("hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle")],
    "lumbar_extension",
    "lumbar_bending",
    "lumbar_rotation",
]
DEG = math.pi / 180
# The held poses of tests/control (rad; every other coordinate at its default, 0). OpenSim signs: knee negative
# in flexion, ankle negative in plantarflexion.
POSES = [
    ("stand_straight", {}),
    ("knee_60_r", {"knee_angle_r": -60 * DEG}),
    ("hip_30_r", {"hip_flexion_r": 30 * DEG}),
    ("ankle_plantar_10_r", {"ankle_angle_r": -10 * DEG}),
    # Hip 40 deg, not 45: gait2392 has ConditionalPathPoints that switch at hip flexion 45 deg (0.785398 rad).
    ("hip_40_knee_90_l", {"hip_flexion_l": 40 * DEG, "knee_angle_l": -90 * DEG}),
]
MOTION_TIMES = [0.01 * k for k in range(21)]
ANALYSIS_END = 0.1
ACTIVATION_EXPONENT = 2
CONVERGENCE = 1e-10
MAX_ITERATIONS = 2000


def locked_model(path):
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    cs = model.getCoordinateSet()
    for name in LOCKED:
        cs.get(name).set_locked(True)
    return model


def full_pose(model, pose):
    cs = model.getCoordinateSet()
    values = {cs.get(i).getName(): cs.get(i).getDefaultValue() for i in range(cs.getSize())}
    values.update(pose)
    return values


def write_motion(model, values, path):
    cs = model.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    with open(path, "w") as f:
        f.write(f"pose\nversion=1\nnRows={len(MOTION_TIMES)}\nnColumns={len(names) + 1}\ninDegrees=yes\nendheader\n")
        f.write("time\t" + "\t".join(names) + "\n")
        for t in MOTION_TIMES:
            row = []
            for n in names:
                c = cs.get(n)
                v = values[n]
                row.append(repr(v / DEG if c.getMotionType() == 1 else v))  # 1: rotational
            f.write(repr(t) + "\t" + "\t".join(row) + "\n")


def read_storage(path):
    text = open(path).read().split("endheader", 1)[1].strip().split("\n")
    header = text[0].split()
    rows = [[float(v) for v in line.split()] for line in text[1:]]
    return header[1:], rows


def static_optimization(model_path, values, work):
    model = locked_model(model_path)
    state = model.initSystem()
    motion = os.path.join(work, "pose.mot")
    write_motion(model, values, motion)
    tool = osim.AnalyzeTool(model)
    tool.setName("so")
    tool.setModel(model)
    tool.setCoordinatesFileName(motion)
    tool.setLowpassCutoffFrequency(-1)
    tool.setInitialTime(0.0)
    tool.setFinalTime(ANALYSIS_END)
    tool.setResultsDir(os.path.join(work, "results"))
    so = osim.StaticOptimization()
    so.setStartTime(0.0)
    so.setEndTime(ANALYSIS_END)
    so.setUseModelForceSet(True)
    so.setActivationExponent(ACTIVATION_EXPONENT)
    so.setUseMusclePhysiology(True)
    so.setConvergenceCriterion(CONVERGENCE)
    so.setMaxIterations(MAX_ITERATIONS)
    tool.getAnalysisSet().cloneAndAppend(so)
    model.addAnalysis(so)
    tool.setStatesFromMotion(state, osim.Storage(motion), True)
    if not tool.run():
        raise RuntimeError("AnalyzeTool failed")
    names, act_rows = read_storage(os.path.join(work, "results", "so_StaticOptimization_activation.sto"))
    fnames, force_rows = read_storage(os.path.join(work, "results", "so_StaticOptimization_force.sto"))
    assert fnames == names, "force and activation columns differ"
    spread = max(abs(r[1 + i] - act_rows[0][1 + i]) for r in act_rows[1:] for i in range(len(names)))
    activations = dict(zip(names, act_rows[0][1:]))
    forces = dict(zip(names, force_rows[0][1:]))
    return activations, forces, spread, len(act_rows)


def hold_torques(model_path, values):
    """Generalized forces holding the pose against gravity alone, per free coordinate."""
    model = locked_model(model_path)
    for i in range(model.getMuscles().getSize()):
        model.getMuscles().get(i).set_appliesForce(False)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    for name, v in values.items():
        cs.get(name).setValue(state, v, False)
    for i in range(cs.getSize()):
        cs.get(i).setSpeedValue(state, 0.0)
    model.realizeVelocity(state)
    tau = osim.InverseDynamicsSolver(model).solve(state, osim.Vector(state.getNU(), 0.0))
    return {name: tau.get(speed_index(model, state, name)) for name in FREE}


def speed_index(model, state, name):
    """Index of a coordinate's speed in the state's U (= its mobility in the solver's result), found by setting it."""
    c = model.getCoordinateSet().get(name)
    c.setSpeedValue(state, 1.0)
    u = state.getU()
    hits = [i for i in range(u.size()) if u.get(i) == 1.0]
    c.setSpeedValue(state, 0.0)
    assert len(hits) == 1, (name, hits)
    return hits[0]


def muscle_torques(model_path, values, forces):
    model = locked_model(model_path)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    for name, v in values.items():
        cs.get(name).setValue(state, v, False)
    model.realizeVelocity(state)
    muscles = model.getMuscles()
    out = {}
    for name in FREE:
        c = cs.get(name)
        out[name] = sum(
            muscles.get(i).getGeometryPath().computeMomentArm(state, c) * forces[muscles.get(i).getName()]
            for i in range(muscles.getSize())
        )
    return out


def main():
    model_path = model_path_from_argv()
    out = {
        "opensim_version": osim.GetVersion(),
        "model": "gait2392_thelen2003muscle.osim",
        "generator": "scripts/reference/static_optimization.py",
        "settings": {
            "locked_coordinates": LOCKED,
            "free_coordinates": FREE,
            "activation_exponent": ACTIVATION_EXPONENT,
            "use_muscle_physiology": True,
            "use_model_force_set": True,
            "convergence_criterion": CONVERGENCE,
            "max_iterations": MAX_ITERATIONS,
            "motion": "every coordinate constant at the pose, rows at t = 0, 0.01, ..., 0.2 s, in degrees",
            "analysis": f"AnalyzeTool, StaticOptimization from 0 to {ANALYSIS_END} s",
            "gravity": None,
            "control_bounds": None,
        },
        "poses": [],
    }
    with tempfile.TemporaryDirectory() as work:
        for label, pose in POSES:
            model = locked_model(model_path)
            model.initSystem()
            g = model.getGravity()
            out["settings"]["gravity"] = [g.get(i) for i in range(3)]
            # The optimiser's bounds: each actuator's min and max control.
            muscles = model.getMuscles()
            out["settings"]["control_bounds"] = {
                muscles.get(i).getName(): [muscles.get(i).getMinControl(), muscles.get(i).getMaxControl()]
                for i in range(muscles.getSize())
            }
            values = full_pose(model, pose)
            activations, forces, spread, rows = static_optimization(model_path, values, work)
            hold = hold_torques(model_path, values)
            produced = muscle_torques(model_path, values, forces)
            mismatch = max(abs(produced[c] - hold[c]) for c in FREE)
            sum_sq = sum(a * a for a in activations.values())
            log(f"{label}: sum of squared activations {sum_sq:.6f}, max |a| {max(activations.values()):.4f}, "
                f"torque mismatch {mismatch:.2e} N m, rows {rows}, spread {spread:.1e}")
            out["poses"].append({
                "label": label,
                "coordinates": values,
                "activations": activations,
                "forces": forces,
                "optimal_force": {m: forces[m] / activations[m] for m in activations},
                "sum_squared_activations": sum_sq,
                "hold_torques": hold,
                "muscle_torques": produced,
                "max_torque_mismatch": mismatch,
                "rows_analysed": rows,
                "max_row_spread": spread,
            })
    write_fixture("static_optimization.json", out)


if __name__ == "__main__":
    main()
