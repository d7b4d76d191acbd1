"""OpenSim 4.6 static optimisation of gait2392 at held poses -> tests/fixtures/opensim/static_optimization.json.

Usage: .venv-osim/bin/python scripts/reference/static_optimization.py [model.osim]     (~2-4 min)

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

Two more runs of the same analysis per pose put back what it leaves out of the muscle, for a like-for-like
comparison with the simulation (OpenSim still does the optimising):
- `with_passive_rigid_tendon`: each muscle's passive fiber force along the tendon (Thelen2003Muscle with its
  fiber where a rigid tendon at slack length puts it) added to the model as a PathSpring on the muscle's own
  path, a Force that is no actuator, so the analysis keeps it in the accelerations it balances; every spring's
  tension is checked against the force it stands for before the run;
- `compliant_equilibrium`: the muscles as the simulation holds them: Model.equilibrateMuscles at the
  activations the optimisation returns gives each fiber and tendon length and passive force; the passive
  forces become PathSprings and each tendon slack length becomes the equilibrium tendon length (so the rigid
  tendon the analysis assumes sits where the compliant one does, and fOpt is the active force at the real fiber
  length); repeated from the rigid-passive activations until no activation moves by 1e-7 (4-7 iterations).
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
# The compliant-tendon fixed point stops when no activation moves by more than this between iterations.
FIXED_POINT_TOLERANCE = 1e-7
FIXED_POINT_MAX_ITERATIONS = 30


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


def static_optimization(model_path, values, work, passive=None, tendon_lengths=None):
    """OpenSim's StaticOptimization at the pose; optionally with each muscle's passive force (N along the tendon)
    added as a PathSpring on its own path, and with tendon slack lengths replaced (the rigid tendon it assumes
    then sits at the given length)."""
    model = locked_model(model_path)
    if passive is not None or tendon_lengths is not None:
        model.initSystem()
        lengths = muscle_lengths(model, values)
        muscles = model.getMuscles()
        for i in range(muscles.getSize()):
            mus = muscles.get(i)
            name = mus.getName()
            if tendon_lengths is not None:
                mus.setTendonSlackLength(tendon_lengths[name])
            tension = 0.0 if passive is None else passive[name]
            if tension > 0:
                # Tension k (L - L0) = the passive force at this (constant) pose; L0 = L / 2 keeps L0 > 0.
                rest = 0.5 * lengths[name]
                spring = osim.PathSpring(f"passive_{name}", rest, tension / (lengths[name] - rest), 0.0)
                spring.set_path(mus.get_path())
                model.addForce(spring)
    if passive is not None:
        check_springs(model, values, passive)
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
    # The force file lists the muscles first (as the activation file), then any PathSpring's tension.
    assert fnames[: len(names)] == names, "force and activation columns differ"
    spread = max(abs(r[1 + i] - act_rows[0][1 + i]) for r in act_rows[1:] for i in range(len(names)))
    activations = dict(zip(names, act_rows[0][1:]))
    forces = dict(zip(names, force_rows[0][1 : 1 + len(names)]))
    return activations, forces, spread, len(act_rows)


def posed_state(model, values):
    state = model.initSystem()
    cs = model.getCoordinateSet()
    for name, v in values.items():
        cs.get(name).setValue(state, v, False)
    for i in range(cs.getSize()):
        cs.get(i).setSpeedValue(state, 0.0)
    return state


def muscle_lengths(model, values):
    state = posed_state(model, values)
    model.realizePosition(state)
    muscles = model.getMuscles()
    return {muscles.get(i).getName(): muscles.get(i).getLength(state) for i in range(muscles.getSize())}


def check_springs(model, values, passive):
    """Every spring pulls with the passive force it stands for (OpenSim's own PathSpring tension at the pose)."""
    state = posed_state(model, values)
    model.realizeDynamics(state)
    forces = model.getForceSet()
    for i in range(forces.getSize()):
        spring = osim.PathSpring.safeDownCast(forces.get(i))
        if spring is None:
            continue
        want = passive[spring.getName().removeprefix("passive_")]
        assert abs(spring.getTension(state) - want) <= 1e-9 * max(1.0, want), (spring.getName(), want)


def rigid_tendon_passive(model_path, values):
    """Passive fiber force along the tendon (N) with each fiber where a rigid tendon at its slack length puts it
    (OpenSim's own pennation model and Thelen2003Muscle at that fiber length)."""
    model = locked_model(model_path)
    state = posed_state(model, values)
    model.realizePosition(state)
    muscles = model.getMuscles()
    for i in range(muscles.getSize()):
        mus = osim.Thelen2003Muscle.safeDownCast(muscles.get(i))
        fiber = mus.getPennationModel().calcFiberLength(mus.getLength(state), mus.getTendonSlackLength())
        mus.setFiberLength(state, fiber)
    model.realizeDynamics(state)
    return {
        muscles.get(i).getName(): osim.Thelen2003Muscle.safeDownCast(muscles.get(i)).getPassiveFiberForceAlongTendon(state)
        for i in range(muscles.getSize())
    }


def equilibrium_muscles(model_path, values, activations):
    """Each Thelen2003Muscle (compliant tendon) at static equilibrium with its activation at the pose
    (Model.equilibrateMuscles): tendon length (m), fiber length (m), passive fiber force along the tendon (N)."""
    model = locked_model(model_path)
    state = posed_state(model, values)
    muscles = model.getMuscles()
    for i in range(muscles.getSize()):
        muscles.get(i).setActivation(state, activations[muscles.get(i).getName()])
    model.equilibrateMuscles(state)
    model.realizeDynamics(state)
    out = {}
    for i in range(muscles.getSize()):
        mus = osim.Thelen2003Muscle.safeDownCast(muscles.get(i))
        out[mus.getName()] = {
            "tendon_length": mus.getTendonLength(state),
            "fiber_length": mus.getFiberLength(state),
            "passive_force": mus.getPassiveFiberForceAlongTendon(state),
        }
    return out


def compliant_static_optimization(model_path, values, work, start):
    """OpenSim's StaticOptimization of the compliant-tendon muscles at their static equilibrium: each muscle's
    passive force as a PathSpring and its rigid tendon at the equilibrium tendon length, for the activations the
    optimisation itself returns (a fixed point, from `start`)."""
    activations = start
    history = []
    for iteration in range(1, FIXED_POINT_MAX_ITERATIONS + 1):
        eq = equilibrium_muscles(model_path, values, activations)
        passive = {k: v["passive_force"] for k, v in eq.items()}
        tendons = {k: v["tendon_length"] for k, v in eq.items()}
        new, forces, spread, rows = static_optimization(model_path, values, work, passive, tendons)
        change = max(abs(new[k] - activations[k]) for k in new)
        history.append(change)
        log(f"  fixed point {iteration}: max activation change {change:.2e}")
        activations = new
        if change < FIXED_POINT_TOLERANCE:
            break
    else:
        raise RuntimeError(f"fixed point did not converge: {history}")
    # The muscles at equilibrium with the final activations: what the last optimisation saw, to the tolerance.
    eq = equilibrium_muscles(model_path, values, activations)
    return activations, forces, eq, passive, tendons, history, spread


def hold_torques(model_path, values):
    """Generalized forces holding the pose against gravity alone, per free coordinate."""
    model = locked_model(model_path)
    for i in range(model.getMuscles().getSize()):
        model.getMuscles().get(i).set_appliesForce(False)
    state = posed_state(model, values)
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
            rigid_passive = rigid_tendon_passive(model_path, values)
            act_rp, forces_rp, spread_rp, _ = static_optimization(model_path, values, work, rigid_passive)
            sum_rp = sum(a * a for a in act_rp.values())
            log(f"  with passive force (rigid tendon): sum of squares {sum_rp:.6f} ({sum_rp / sum_sq:.3f} x plain)")
            act_c, forces_c, eq_c, passive_c, tendons_c, history, spread_c = compliant_static_optimization(
                model_path, values, work, act_rp
            )
            sum_c = sum(a * a for a in act_c.values())
            log(f"  compliant tendon at equilibrium: sum of squares {sum_c:.6f} ({sum_c / sum_sq:.3f} x plain)")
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
                "with_passive_rigid_tendon": {
                    "passive_forces": rigid_passive,
                    "activations": act_rp,
                    "sum_squared_activations": sum_rp,
                    "max_row_spread": spread_rp,
                },
                "compliant_equilibrium": {
                    "passive_forces": passive_c,
                    "tendon_lengths": tendons_c,
                    "activations": act_c,
                    "sum_squared_activations": sum_c,
                    "final_equilibrium": eq_c,
                    "fixed_point_changes": history,
                    "max_row_spread": spread_c,
                },
            })
    write_fixture("static_optimization.json", out)


if __name__ == "__main__":
    main()
