"""Forward simulations of other OpenSim models under constant excitations -> tests/fixtures/opensim/forward_models.json.

Usage: .venv-osim/bin/python scripts/reference/forward_models.py [model-dir] [--core opensim-core-dir] [case ...]
       (model-dir: ../shared/opensim by default; opensim-core-dir: ../opensim-core by default, a checkout of
       github.com/opensim-org/opensim-core for the cases whose model it ships; cases by name, all by default;
       minutes for gait2354, 4-6 minutes a subject_walk_scaled case)

Models from opensim-core (Apache License 2.0; converted for the tests into tests/fixtures/opensim/models/):
squatToStand_3dof9musc (Bindings/Python/tutorials/resources/Tutorial 8/: Rajagopal 2016 reduced to the right
leg on a foot welded to ground, 9 Millard muscles, the patella on a CoordinateCouplerConstraint) and
subject_walk_scaled (OpenSim/Examples/Moco/example3DWalking/: Moco's scaled Rajagopal 2016, 80 Millard muscles,
walker knees whose one coordinate drives three rotations and three translations, patellae on couplers),
leg6dof9musc (Applications/CMC/tests/resources/: one leg of 9 Thelen muscles, an OpenSim 2.x document) and
Rajagopal2015_right_leg_9musc (OpenSim/Sandbox/Moco/sandboxOneLegCouplerKnee/: Rajagopal 2015's right leg, 9
Millard muscles with rigid tendons) and PathOnConstrainedBodyMomentArmTest (OpenSim/Simulation/Test/: a leg whose
knee translations and patella follow CoordinateCouplerConstraints of the knee angle, one Thelen vastus).

Each case: a fresh model, the file's own locked coordinates plus the case's `locked` (gait2354: its pelvis, the
root, and as forward.py for gait2392 its lumbar, subtalar and mtp joints), a PrescribedController giving every muscle a Constant excitation (named muscles their value, others 0),
the case's `unwrapped` muscles' PathWrapSets emptied, default pose (a case's `initial` values set as the coordinates' defaults first, the range widened to hold
them where it does not), zero speeds, each muscle's activation set to its excitation, fibers equilibrated by
Model.equilibrateMuscles, then Manager.integrate to 2 s (OpenSim's default integrator and accuracy). Every
coordinate is recorded every 0.01 s, with the mean of the last 0.5 s. Existing cases in the file are kept, so
one case can be regenerated alone.
"""

import json
import os
import sys
import time

import opensim as osim
from osim_common import FIXTURE_DIR, REPO_ROOT, log, write_fixture

DURATION = 2.0
REPORT_DT = 0.01
MEAN_WINDOW = 0.5
WALL_LIMIT_S = 45 * 60
FIXTURE = "forward_models.json"
DEFAULT_DIR = os.path.abspath(os.path.join(REPO_ROOT, "..", "shared", "opensim"))
DEFAULT_CORE = os.path.abspath(os.path.join(REPO_ROOT, "..", "opensim-core"))
SQUAT = "Bindings/Python/tutorials/resources/Tutorial 8/squatToStand_3dof9musc.osim"
WALK = "OpenSim/Examples/Moco/example3DWalking/subject_walk_scaled.osim"
ORIENTATION_IK = "OpenSim/Sandbox/futureOrientationInverseKinematics.osim"
BLOCK = "Applications/CMC/tests/resources/block_hanging_RigidTendonMuscle.osim"
TASK_SPACE = "OpenSim/Sandbox/TaskSpace/futureTaskSpace.osim"
TASK_SPACE_SHOULDER = ["arm_flex_r", "arm_add_r", "arm_rot_r", "pro_sup_r"]
TASK_SPACE_REST = {m: 0.02 for m in ("BIClong", "TRIlong", "PT", "BRD", "DELT1", "DELT2", "DELT3")}
LEG6 = "Applications/CMC/tests/resources/leg6dof9musc.osim"
ONE_LEG = "OpenSim/Sandbox/Moco/sandboxOneLegCouplerKnee/Rajagopal2015_right_leg_9musc.osim"
CONSTRAINED_KNEE = "OpenSim/Simulation/Test/PathOnConstrainedBodyMomentArmTest.osim"
WRIST = "OpenSim/Simulation/Test/wrist_mass.osim"
NECK = "OpenSim/Tools/Test/Neck3dof_point_constraint.osim"
SHOULDER = "OpenSim/Tests/shared/ThoracoscapularShoulderModel.osim"
SHOULDER_THORAX = ["ground_thorax_rot_x", "ground_thorax_rot_y", "ground_thorax_rot_z"]
WRIST_FINGERS = ["MCP2_lateral", "MCP2_flex", "PIP_flex", "DIP_flex", "thumb_abd", "thumb_flex"]
ONE_LEG_MUSCLES = ("bifemsh_r", "med_gas_r", "glut_max2_r", "psoas_r", "rect_fem_r", "semimem_r", "soleus_r",
                   "tib_ant_r", "vas_int_r")
PELVIS = ["pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz"]
# As forward.py locks gait2392: the root, and the joints no muscle holds up (the torso would fall over, the toes
# swing without end), so that the steady state is the legs' under their muscles.
GAIT2354_LOCKED = PELVIS + ["lumbar_extension", "lumbar_bending", "lumbar_rotation"] + [
    f"{c}_{s}" for c in ("subtalar_angle", "mtp_angle") for s in ("r", "l")
]

# subject_walk_scaled with its root held and what no muscle holds up (lumbar and arms: CoordinateActuators,
# left at control 0; the toes), so the legs move under their muscles alone: hips, walker knees, ankles.
WALK_LOCKED = PELVIS + ["lumbar_extension", "lumbar_bending", "lumbar_rotation", "mtp_angle_r", "mtp_angle_l"] + [
    f"{c}_{s}" for c in ("arm_flex", "arm_add", "arm_rot", "elbow_flex", "pro_sup") for s in ("r", "l")
]

CASES = [
    # The block on its slider: one muscle stronger than the other pulls it toward its side.
    {"name": "tug_of_war_muscle1", "model": "Tug_of_War.osim", "locked": [],
     "excitations": {"muscle1": 0.6, "muscle2": 0.1}},
    {"name": "tug_of_war_muscle2", "model": "Tug_of_War.osim", "locked": [],
     "excitations": {"muscle1": 0.05, "muscle2": 0.3}},
    # The same block pulled by OpenSim's Millard2012EquilibriumMuscles (its own muscle names).
    {"name": "tug_of_war_millard", "model": "Tug_of_War_Millard.osim", "locked": [],
     "excitations": {"RightMuscle": 0.6, "LeftMuscle": 0.1}},
    # At 1e-6: at the default 1e-3 OpenSim's own hip rotation R ends 2.1 deg from its 1e-6 run's (hamstrings).
    {"name": "gait2354_hamstrings", "model": "gait2354_simbody.osim", "locked": GAIT2354_LOCKED, "accuracy": 1e-6,
     "excitations": {"bifemlh_r": 0.4, "bifemsh_r": 0.4}},
    {"name": "gait2354_iliopsoas_soleus", "model": "gait2354_simbody.osim", "locked": GAIT2354_LOCKED, "accuracy": 1e-6,
     "excitations": {"iliacus_r": 0.5, "psoas_r": 0.5, "soleus_l": 0.5}},
    {"name": "arm26_biceps", "model": "arm26.osim", "locked": [],
     "excitations": {"BIClong": 0.5, "BICshort": 0.5, "BRA": 0.3}},
    {"name": "arm26_triceps", "model": "arm26.osim", "locked": [],
     "excitations": {"TRIlong": 0.4, "TRIlat": 0.4, "TRImed": 0.4}},
    # The squat model hung from its welded foot (ankle held at pi: the tibia hangs down, the femur, pelvis and
    # torso below the knee, a pendulum): the quadriceps, inserted on the patella (which the knee's coupler
    # moves), swing the knee against the body's weight.
    {"name": "squat_hung_quadriceps", "core": SQUAT, "model": "squatToStand_3dof9musc.osim",
     "locked": ["hip_flexion_r", "ankle_angle_r"], "initial": {"ankle_angle_r": 3.141592653589793},
     "excitations": {"vas_int_r": 0.5, "rect_fem_r": 0.5}},
    # The same with the two muscles' PathWrapSets emptied: straight paths, whose point forces on the patella the
    # coupler must carry to the knee (the wrapped ones reach it as generalized forces).
    {"name": "squat_hung_quadriceps_unwrapped", "core": SQUAT, "model": "squatToStand_3dof9musc.osim",
     "locked": ["hip_flexion_r", "ankle_angle_r"], "initial": {"ankle_angle_r": 3.141592653589793},
     "unwrapped": ["vas_int_r", "rect_fem_r"], "excitations": {"vas_int_r": 0.5, "rect_fem_r": 0.5}},
    # Rajagopal's legs, pelvis held. Seated: hips held at 90 deg of flexion, knees starting at 90 deg, shanks
    # hanging; the right quadriceps (over the patella, which the knee's coupler moves) lift the right shank
    # against its weight, the left hangs.
    {"name": "walk_seated_quadriceps", "core": WALK, "model": "subject_walk_scaled.osim",
     "locked": WALK_LOCKED + [f"hip_{c}_{s}" for c in ("flexion", "adduction", "rotation") for s in ("r", "l")],
     "initial": {"hip_flexion_r": 1.5707963267948966, "hip_flexion_l": 1.5707963267948966,
                 "knee_angle_r": 1.5707963267948966, "knee_angle_l": 1.5707963267948966},
     "excitations": {"recfem_r": 0.2, "vasint_r": 0.2, "vaslat_r": 0.2, "vasmed_r": 0.2}},
    # Standing legs, the right quadriceps: the knee goes past its range's bound at 0 to -44 deg (OpenSim's forward
    # dynamics does not hold `clamped`), where the walker knee's polynomials run on.
    {"name": "walk_quadriceps", "core": WALK, "model": "subject_walk_scaled.osim", "locked": WALK_LOCKED,
     "excitations": {"recfem_r": 0.3, "vasint_r": 0.3, "vaslat_r": 0.3, "vasmed_r": 0.3}},
    # Standing legs: hamstrings and calf of the left leg, hip flexor and extensor of the right.
    {"name": "walk_hamstrings_calf", "core": WALK, "model": "subject_walk_scaled.osim", "locked": WALK_LOCKED,
     "excitations": {"bflh_l": 0.3, "semimem_l": 0.3, "semiten_l": 0.3, "gasmed_l": 0.3, "soleus_l": 0.3,
                     "glmax2_r": 0.3, "iliacus_r": 0.3}},
    # futureTaskSpace's two arms on a torso its file locks (opensim-core's TaskSpace sandbox, 3.x): the right arm's
    # seven Schutte1993Muscle_Deprecated (their curves at the class's defaults). The shoulder's three coordinates
    # free, its muscles swing the arm without a rest (OpenSim's integrator fails at 1.28 s, the arm rotated 7 rad),
    # so the elbow case holds the shoulder and the shoulder case its adduction and rotation. Every muscle is given
    # at least its min_control of 0.02 (OpenSim does not hold controls within their bounds, the project does).
    {"name": "task_space_elbow", "core": TASK_SPACE, "model": "futureTaskSpace.osim", "locked": TASK_SPACE_SHOULDER,
     "excitations": {**TASK_SPACE_REST, "BIClong": 0.5, "BRD": 0.4, "PT": 0.2, "TRIlong": 0.2}},
    {"name": "task_space_shoulder", "core": TASK_SPACE, "model": "futureTaskSpace.osim",
     "locked": ["arm_add_r", "arm_rot_r", "pro_sup_r"],
     "excitations": {**TASK_SPACE_REST, "DELT1": 0.5, "DELT3": 0.3, "BIClong": 0.5, "BRD": 0.4, "TRIlong": 0.2}},
    # The same arm in opensim-core's orientation-IK sandbox, its muscles mixed: BIClong and TRIlong
    # Thelen2003Muscles, PT and BRD Schutte1993Muscle_Deprecated; shoulder and forearm held, the elbow from 0.
    {"name": "orientation_ik_elbow_mixed", "core": ORIENTATION_IK, "model": "futureOrientationInverseKinematics.osim",
     "locked": TASK_SPACE_SHOULDER, "excitations": {"BIClong": 0.6, "BRD": 0.5, "PT": 0.25, "TRIlong": 0.1}},
    # opensim-core's 1 kg block hung from the ground by one RigidTendonMuscle (CMC's test model): the muscle lifts
    # it against its weight to where its force holds it.
    {"name": "block_rigid_tendon", "core": BLOCK, "model": "block_hanging_RigidTendonMuscle.osim", "locked": [],
     "excitations": {"muscle": 0.3}},
    # leg6dof9musc (an OpenSim 2.x document), pelvis, hip and knee held: every muscle at 0.3, the foot turns down
    # on its ankle under the calf to -77 deg. Its toes, welded to the calcaneus, have principal moments of inertia
    # 0, 0 and 9.0e-4 kg m^2 (the file's), which Simbody takes as they are.
    {"name": "leg6_ankle_cocontraction", "core": LEG6, "model": "leg6dof9musc.osim",
     "locked": ["pelvis_tilt", "pelvis_tx", "pelvis_ty", "hip_flexion_r", "knee_angle_r"],
     "excitations": {m: 0.3 for m in ("bifemlh_r", "bifemsh_r", "glut_max2_r", "psoas_r", "rect_fem_r",
                                        "vas_int_r", "med_gas_r", "soleus_r", "tib_ant_r")}},
    # opensim-core's one-leg Rajagopal 2015 (Moco sandbox: 9 Millard muscles with rigid tendons, a walker knee, the
    # patella on a coupler, its calcaneus 1.25 kg welded to a 0.1 kg talus), pelvis held: the soleus alone at 0.5
    # turns the foot down at about the muscle's largest shortening speed (-0.19 rad in 20 ms), and every muscle
    # at 0.05.
    {"name": "one_leg_soleus", "core": ONE_LEG, "model": "Rajagopal2015_right_leg_9musc.osim", "locked": PELVIS,
     "excitations": {"soleus_r": 0.5}},
    {"name": "one_leg_all", "core": ONE_LEG, "model": "Rajagopal2015_right_leg_9musc.osim", "locked": PELVIS,
     "excitations": {m: 0.05 for m in ONE_LEG_MUSCLES}},
    # The same leg with only its knee free, every muscle at 0.05: the knee hyperextends past its range's bound at
    # 10 deg (clamped in the file, which OpenSim's forward dynamics does not hold) to 14 deg, where the
    # ConditionalPathPoints read the knee where it is.
    {"name": "leg6_knee_past_range", "core": LEG6, "model": "leg6dof9musc.osim",
     "locked": ["pelvis_tilt", "pelvis_tx", "pelvis_ty", "hip_flexion_r", "ankle_angle_r"],
     "excitations": {m: 0.05 for m in ("bifemlh_r", "bifemsh_r", "glut_max2_r", "psoas_r", "rect_fem_r",
                                         "vas_int_r", "med_gas_r", "soleus_r", "tib_ant_r")}},
    # opensim-core's moment-arm test leg: a femur welded to ground, a knee whose two translations are coordinates
    # of their own that CoordinateCouplerConstraints tie to knee_angle_r, the patella on couplers of it too, one
    # Thelen vastus. From 69 deg of flexion the shank swings under its weight (the vastus at its floor), and the
    # vastus at 0.2 lifts it. At the default accuracy (1e-3) OpenSim's integrator loses the swing's energy as the
    # vastus lengthens at its floor (the knee 5.5 deg short of its 1e-5 and 1e-7 runs at 1.1 s, which agree within
    # 0.1 deg), so these run at 1e-7.
    {"name": "constrained_knee_swing", "core": CONSTRAINED_KNEE, "model": "PathOnConstrainedBodyMomentArmTest.osim",
     "locked": [], "initial": {"knee_angle_r": -1.2}, "excitations": {"vas_int_r": 0.0}, "accuracy": 1e-7},
    {"name": "constrained_knee_vastus", "core": CONSTRAINED_KNEE, "model": "PathOnConstrainedBodyMomentArmTest.osim",
     "locked": [], "initial": {"knee_angle_r": -1.2}, "excitations": {"vas_int_r": 0.2}, "accuracy": 1e-7},
    # opensim-core's wrist (MoBL-ARMS's carpal chain, every body 1 kg: wrist_mass.osim), forearm held: flexion's
    # couplers move the proximal and distal rows, deviation's joint moves on its own below the proximal row's
    # follower (which the Rapier construction cannot join: these run in the model's own coordinates). The flexors
    # and the ulnar extensor with the fingers held; then the finger flexors with the index finger free.
    {"name": "wrist_flexors", "core": WRIST, "model": "wrist_mass.osim",
     "locked": ["elbow_flexion", "pro_sup", *WRIST_FINGERS], "excitations": {"FCR": 0.3, "FCU": 0.3, "ECU": 0.1},
     "accuracy": 1e-6},
    {"name": "wrist_fingers", "core": WRIST, "model": "wrist_mass.osim",
     "locked": ["elbow_flexion", "pro_sup", "MCP2_lateral", "thumb_abd", "thumb_flex"],
     "excitations": {"FDSI": 0.2, "FDPI": 0.2, "EDCI": 0.1, "ECRL": 0.2}, "accuracy": 1e-6},
    # opensim-core's neck (Neck3dof: seven vertebrae on couplers of the head's pitch, roll and yaw, the skull's
    # load cell held to the ground by a PointConstraint, the spine free to turn on the ground): two muscles turn
    # the head about the held point.
    {"name": "neck_point_constraint", "core": NECK, "model": "Neck3dof_point_constraint.osim", "locked": [],
     "excitations": {"stern_mast_L": 0.3, "splen_cap_sklc6_R": 0.2}, "accuracy": 1e-6},
    # opensim-core's thoracoscapular shoulder (33 Millard muscles; the scapula on a ScapulothoracicJoint, sliding on
    # the thorax's ellipsoid as it turns, and held to the clavicle by the AC PointConstraint), thorax and arm held:
    # the serratus and the middle trapezius turn the scapula up and the clavicle back. (With the arm free OpenSim's
    # Millard rhomboid fails within 0.25 s: "Fiber velocity Newton method did not converge".)
    {"name": "shoulder_scapula", "core": SHOULDER, "model": "ThoracoscapularShoulderModel.osim",
     "locked": SHOULDER_THORAX + ["plane_elv", "shoulder_elv", "axial_rot"], "accuracy": 1e-6,
     "excitations": {"SerratusAnterior_I": 0.2, "SerratusAnterior_M": 0.2, "TrapeziusScapula_M": 0.2}},
]


def build(path, case):
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    known = {model.getMuscles().get(i).getName() for i in range(model.getMuscles().getSize())}
    unknown = sorted(set(case["excitations"]) - known)
    assert not unknown, f"{case['name']}: no muscles {unknown} in {case['model']}"
    cs = model.getCoordinateSet()
    for name, value in case.get("initial", {}).items():
        c = cs.get(name)
        if value > c.getRangeMax():
            c.setRangeMax(value)
        if value < c.getRangeMin():
            c.setRangeMin(value)
        c.set_default_value(value)
    for name in case["locked"]:
        cs.get(name).set_locked(True)
    for name in case.get("unwrapped", []):
        model.getMuscles().get(name).updGeometryPath().updWrapSet().clearAndDestroy()
    muscles = model.getMuscles()
    controller = osim.PrescribedController()
    controller.setName("constant_excitations")
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        controller.addActuator(m)
        controller.prescribeControlForActuator(m.getName(), osim.Constant(case["excitations"].get(m.getName(), 0.0)))
    model.addController(controller)
    state = model.initSystem()
    for i in range(cs.getSize()):
        c = cs.get(i)
        c.setValue(state, c.getDefaultValue(), False)
        c.setSpeedValue(state, 0.0)
    model.assemble(state)
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        m.setActivation(state, case["excitations"].get(m.getName(), 0.0))
    model.equilibrateMuscles(state)
    return model, state


def run_case(directory, core, case):
    path = os.path.join(core, case["core"]) if "core" in case else os.path.join(directory, case["model"])
    model, state = build(path, case)
    cs = model.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    file_locked = [n for n in names if cs.get(n).get_locked() and n not in case["locked"]]
    manager = osim.Manager(model)
    if "accuracy" in case:
        manager.setIntegratorAccuracy(case["accuracy"])
    state.setTime(0.0)
    manager.initialize(state)
    rows = [[0.0] + [cs.get(c).getValue(state) for c in names]]
    t0 = time.perf_counter()
    aborted = False
    for k in range(1, round(DURATION / REPORT_DT) + 1):
        state = manager.integrate(k * REPORT_DT)
        rows.append([state.getTime()] + [cs.get(c).getValue(state) for c in names])
        if k % 20 == 0:
            log(f"  {case['name']}: t={state.getTime():.2f} s, wall {time.perf_counter() - t0:.1f} s")
        if time.perf_counter() - t0 > WALL_LIMIT_S:
            aborted = True
            break
    window = [r for r in rows if r[0] >= rows[-1][0] - MEAN_WINDOW - 1e-9]
    mean = {c: sum(r[1 + j] for r in window) / len(window) for j, c in enumerate(names)}
    motion = {c: cs.get(c).getMotionType() for c in names}
    return {
        "name": case["name"],
        "model": case["model"],
        "source": case.get("core", case["model"]),
        "locked": case["locked"],
        "initial": case.get("initial", {}),
        "unwrapped": case.get("unwrapped", []),
        "file_locked": file_locked,
        "excitations": case["excitations"],
        "accuracy": case.get("accuracy", 1e-3),
        "columns": ["time", *names],
        "translational": [c for c in names if motion[c] == 2],
        "rows": rows,
        "last_half_second_mean": mean,
        "wall_s": time.perf_counter() - t0,
        "aborted": aborted,
    }


def main():
    args = sys.argv[1:]
    core = DEFAULT_CORE
    if "--core" in args:
        k = args.index("--core")
        core = os.path.abspath(args[k + 1])
        del args[k : k + 2]
    directory = os.path.abspath(args[0]) if args and os.path.isdir(args[0]) else DEFAULT_DIR
    wanted = [a for a in args if not os.path.isdir(a)] or [c["name"] for c in CASES]
    path = os.path.join(FIXTURE_DIR, FIXTURE)
    old = json.load(open(path)) if os.path.exists(path) else {"cases": []}
    kept = {c["name"]: c for c in old["cases"]}
    out = {
        "opensim_version": osim.GetVersion(),
        "generator": "scripts/reference/forward_models.py",
        "settings": {
            "duration_s": DURATION,
            "report_interval_s": REPORT_DT,
            "initial_pose": "model defaults (a case's initial values made the defaults), zero speeds (Model.assemble)",
            "initial_activation": "set to the excitation (0 for unnamed muscles), as clamped by OpenSim",
            "initial_fibers": "Model.equilibrateMuscles",
            "controller": "PrescribedController, Constant excitation for every muscle (0 unless named)",
            "integrator": "OpenSim 4.6 Manager default (RungeKuttaMerson, accuracy 1e-3; a case's `accuracy` where given)",
        },
        "cases": [],
    }
    for case in CASES:
        if case["name"] in wanted:
            log(f"case {case['name']}: {case['excitations']}")
            kept[case["name"]] = run_case(directory, core, case)
            log(f"case {case['name']}: wall {kept[case['name']]['wall_s']:.1f} s")
        if case["name"] in kept:
            out["cases"].append(kept[case["name"]])
        write_fixture(FIXTURE, out)


if __name__ == "__main__":
    main()
