"""Forward simulations of gait2392 under constant excitations -> tests/fixtures/opensim/forward.json.

Usage: .venv-osim/bin/python scripts/reference/forward.py [model.osim]     (slow: minutes per pattern)

Pelvis (6), lumbar (3), subtalar and mtp (both sides) are locked, so the free coordinates are hip flexion,
adduction, rotation, knee and ankle of both legs. Each pattern: a fresh model, a PrescribedController giving
every muscle a Constant excitation (the named muscles their value, all others 0), default pose, zero speeds,
each muscle's initial activation set to its excitation (OpenSim clamps to its minimum activation), fibers
equilibrated by Model.equilibrateMuscles, then Manager.integrate to 2 s with OpenSim's default integrator and
accuracy. The free coordinates are recorded every 0.01 s. The file is rewritten after each pattern.
"""

import time

import opensim as osim
from osim_common import SIDES, load_model, log, model_path_from_argv, write_fixture

DURATION = 2.0
REPORT_DT = 0.01
MEAN_WINDOW = 0.5
# Give up on a pattern that takes longer than this much wall time (the brief's limit), keeping its rows.
WALL_LIMIT_S = 20 * 60
LOCKED = [
    "pelvis_tilt",
    "pelvis_list",
    "pelvis_rotation",
    "pelvis_tx",
    "pelvis_ty",
    "pelvis_tz",
    "lumbar_extension",
    "lumbar_bending",
    "lumbar_rotation",
    *[f"{c}_{s}" for c in ("subtalar_angle", "mtp_angle") for s in SIDES],
]
FREE = [f"{c}_{s}" for s in SIDES for c in ("hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle")]
PATTERNS = [
    ("passive", {}),
    ("hamstrings", {"semimem_r": 0.3, "semiten_r": 0.3, "bifemlh_r": 0.3, "bifemsh_r": 0.3}),
    ("sartorius_gracilis", {"sar_r": 0.5, "grac_r": 0.5}),
    ("iliopsoas", {"iliacus_r": 0.5, "psoas_r": 0.5}),
    ("soleus", {"soleus_r": 0.5}),
    # The 2014 report's knee-flexion experiment (sartorius, gracilis, vastus intermedius).
    ("seed_experiment", {"sar_r": 0.3, "grac_r": 0.3, "vas_int_r": 0.3}),
]


def build(model_path, excitations):
    """A fresh model with the locks and the constant-excitation controller, initialised and equilibrated."""
    osim.Logger.setLevelString("error")
    model = osim.Model(model_path)
    cs = model.getCoordinateSet()
    for name in LOCKED:
        cs.get(name).set_locked(True)
    muscles = model.getMuscles()
    controller = osim.PrescribedController()
    controller.setName("constant_excitations")
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        controller.addActuator(m)
        controller.prescribeControlForActuator(m.getName(), osim.Constant(excitations.get(m.getName(), 0.0)))
    model.addController(controller)
    state = model.initSystem()
    for i in range(cs.getSize()):
        c = cs.get(i)
        c.setValue(state, c.getDefaultValue(), False)
        c.setSpeedValue(state, 0.0)
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        u = excitations.get(m.getName(), 0.0)
        m.setActivation(state, u)
    model.equilibrateMuscles(state)
    return model, state


def activations(model, state, names):
    model.realizeDynamics(state)
    muscles = model.getMuscles()
    return {n: muscles.get(n).getActivation(state) for n in names}


def run_pattern(model_path, name, excitations):
    model, state = build(model_path, excitations)
    cs = model.getCoordinateSet()
    muscles = model.getMuscles()
    all_names = [muscles.get(i).getName() for i in range(muscles.getSize())]
    unnamed = [n for n in all_names if n not in excitations]
    act0 = activations(model, state, all_names)
    model.realizeVelocity(state)
    controls = model.getControls(state)
    manager = osim.Manager(model)
    state.setTime(0.0)
    manager.initialize(state)
    rows = [[0.0] + [cs.get(c).getValue(state) for c in FREE]]
    steps = round(DURATION / REPORT_DT)
    aborted = False
    t0 = time.perf_counter()
    for k in range(1, steps + 1):
        state = manager.integrate(k * REPORT_DT)
        rows.append([state.getTime()] + [cs.get(c).getValue(state) for c in FREE])
        if k % 10 == 0:
            wall = time.perf_counter() - t0
            log(f"  {name}: t={state.getTime():.2f} s, wall {wall:.1f} s, knee_r {rows[-1][1 + FREE.index('knee_angle_r')]:.4f}")
            if wall > WALL_LIMIT_S:
                aborted = True
                log(f"  {name}: over {WALL_LIMIT_S} s of wall time, stopping at t={state.getTime():.2f} s")
                break
    wall = time.perf_counter() - t0
    act1 = activations(model, state, all_names)
    window = [r for r in rows if r[0] >= rows[-1][0] - MEAN_WINDOW - 1e-9]
    mean = {c: sum(r[1 + j] for r in window) / len(window) for j, c in enumerate(FREE)}
    ctrl = {n: controls.get(all_names.index(n)) for n in all_names} if controls.size() == len(all_names) else {}
    return {
        "name": name,
        "excitations": dict(excitations),
        "columns": ["time", *FREE],
        "rows": rows,
        "last_half_second_mean": mean,
        "wall_s": wall,
        "aborted": aborted,
        "activation_record": {
            "note": "getActivation at t=0 (after equilibrateMuscles) and at the last row; unnamed muscles had excitation 0",
            "named_t0": {n: act0[n] for n in excitations},
            "named_end": {n: act1[n] for n in excitations},
            "unnamed_t0_min": min(act0[n] for n in unnamed),
            "unnamed_t0_max": max(act0[n] for n in unnamed),
            "unnamed_end_min": min(act1[n] for n in unnamed),
            "unnamed_end_max": max(act1[n] for n in unnamed),
            "controls_t0_named": {n: ctrl[n] for n in excitations} if ctrl else None,
            "controls_t0_unnamed_max": max(ctrl[n] for n in unnamed) if ctrl else None,
        },
    }


def write_patterns(model_path, model_name, fixture_name, generator):
    """Runs every pattern on the model and writes the fixture, rewritten after each pattern."""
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
    out = {"opensim_version": osim.GetVersion(), "model": model_name, "generator": generator,
           "settings": settings, "patterns": []}
    for name, excitations in PATTERNS:
        log(f"pattern {name}: {excitations}")
        result = run_pattern(model_path, name, excitations)
        mean = result["last_half_second_mean"]
        log(f"pattern {name}: wall {result['wall_s']:.1f} s, mean knee_r {mean['knee_angle_r']:.4f} rad, "
            f"ankle_r {mean['ankle_angle_r']:.4f} rad, hip_flexion_r {mean['hip_flexion_r']:.4f} rad")
        out["patterns"].append(result)
        write_fixture(fixture_name, out)


def main():
    write_patterns(model_path_from_argv(), "gait2392_thelen2003muscle.osim", "forward.json",
                   "scripts/reference/forward.py")


if __name__ == "__main__":
    main()
