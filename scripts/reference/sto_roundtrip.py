"""Does OpenSim 4.6 read our states file back? Writes tests/fixtures/opensim/sto_roundtrip.json.

Runs the project's CLI (`npm run -s sim -- run ... --format sto`) for a 0.5 s run of gait2392 on the fixed
pelvis, then reads the file as the OpenSim GUI and scripts do: `Storage(file)` and
`StatesTrajectory.createFromStatesStorage(model, storage)` with its defaults (allowMissingColumns=False,
allowExtraColumns=False, assemble=False), and also through the file path (TimeSeriesTable, STOFileAdapter).
For every state it records the time; for a few states every coordinate's value and speed and a few muscles'
activation, fiber length and tendon force, as the model reads them from the state (tendon force at
realizeDynamics). It checks that what OpenSim read equals the numbers in the file, and records
model.getStateVariableNames(), which the file's columns must be. It also reads the same run's `--format mot`
with Storage (inDegrees) and SimbodyEngine.convertDegreesToRadians, and compares its gait2392 coordinates with
the .sto's values.

    .venv-osim/bin/python scripts/reference/sto_roundtrip.py [path/to/gait2392_thelen2003muscle.osim]   # ~40 s
"""

import math
import os
import subprocess
import tempfile

import opensim as osim
from osim_common import REPO_ROOT, load_model, log, model_path_from_argv, write_fixture

# The run: hamstrings and a vastus at constant excitations, OpenSim's preset, lumbar locked (as forward.py).
CLI_ARGS = [
    "run",
    "--activations",
    '{"semimem_r": 0.6, "semiten_r": 0.6, "bifemlh_r": 0.6, "vas_int_l": 0.5, "soleus_r": 0.4}',
    "--duration",
    "0.5",
    "--preset",
    "opensim",
    "--pelvis",
    "fixed",
    "--lock-lumbar",
    "true",
    "--sample-dt",
    "0.01",
    "--format",
    "sto",
]
# States whose coordinates and muscles are recorded (indices into the trajectory; -1: the last).
SAMPLED_STATES = (0, 1, 25, -1)
MUSCLES = ("semimem_r", "bifemlh_r", "vas_int_l", "soleus_r", "sar_r", "glut_max1_l")


def file_table(path):
    """The file's labels and rows as Python reads them (the reference for what OpenSim read)."""
    with open(path) as f:
        lines = f.read().split("\n")
    end = lines.index("endheader")
    labels = lines[end + 1].split("\t")
    rows = [[float(x) for x in line.split("\t")] for line in lines[end + 2 :] if line]
    return labels, rows


def analyze_mot(model_path, mot_path, tmp, sto_labels, sto_rows):
    """Runs OpenSim's AnalyzeTool over the .mot (setStatesFromMotion, in degrees) with a Kinematics analysis, as
    the GUI's Analyze tool does, and compares the coordinates it reports (radians) with the .sto's values."""
    model = osim.Model(model_path)
    state = model.initSystem()
    tool = osim.AnalyzeTool(model)
    tool.setName("roundtrip")
    tool.setCoordinatesFileName(mot_path)
    tool.setLowpassCutoffFrequency(-1)
    motion = osim.Storage(mot_path)
    tool.setInitialTime(motion.getFirstTime())
    tool.setFinalTime(motion.getLastTime())
    kinematics = osim.Kinematics()
    kinematics.setInDegrees(False)
    tool.getAnalysisSet().cloneAndAppend(kinematics)
    tool.setResultsDir(tmp)
    tool.setModel(model)
    tool.setStatesFromMotion(state, motion, True)
    ran = bool(tool.run())
    q = osim.Storage(os.path.join(tmp, "roundtrip_Kinematics_q.sto"))
    labels = [q.getColumnLabels().get(i) for i in range(q.getColumnLabels().getSize())]
    coordinates = model.getCoordinateSet()
    worst = 0.0
    compared = 0
    for k in range(q.getSize()):
        data = q.getStateVector(k).getData()
        for j, name in enumerate(labels[1:]):
            if not coordinates.contains(name):
                continue
            joint = coordinates.get(name).getJoint().getName()
            label = f"/jointset/{joint}/{name}/value"
            if label not in sto_labels:
                continue
            worst = max(worst, abs(data.get(j) - sto_rows[k][column_of(sto_labels, label)]))
            compared += 1
    log("AnalyzeTool over the .mot: ran", ran, "rows", q.getSize(), "worst |Kinematics q - sto|", worst)
    return {"ran": ran, "rows": q.getSize(), "values_compared": compared, "worst_kinematics_minus_sto": worst}


def column_of(labels, label):
    return labels.index(label)


def main():
    model_path = model_path_from_argv()
    model, _ = load_model(model_path)
    names = model.getStateVariableNames()
    state_names = [names.get(i) for i in range(names.getSize())]

    log("running the CLI:", " ".join(CLI_ARGS))
    sto_text = subprocess.run(
        ["npm", "run", "-s", "sim", "--", *CLI_ARGS], cwd=REPO_ROOT, check=True, capture_output=True, text=True
    ).stdout
    mot_args = [a if a != "sto" else "mot" for a in CLI_ARGS]
    mot_text = subprocess.run(
        ["npm", "run", "-s", "sim", "--", *mot_args], cwd=REPO_ROOT, check=True, capture_output=True, text=True
    ).stdout
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "states.sto")
        with open(path, "w") as f:
            f.write(sto_text)
        labels, rows = file_table(path)
        storage = osim.Storage(path)
        traj = osim.StatesTrajectory.createFromStatesStorage(model, storage)
        # The path overload reads through TimeSeriesTable (STOFileAdapter): it must agree.
        traj_table = osim.StatesTrajectory.createFromStatesStorage(model, path)
        assert traj.getSize() == traj_table.getSize() == len(rows), (traj.getSize(), traj_table.getSize(), len(rows))
        # The same run's .mot: Storage reads it in degrees, and the model's SimbodyEngine converts it to radians
        # as OpenSim's tools do; every coordinate of gait2392 in it must then equal the .sto's value.
        mot_path = os.path.join(tmp, "coordinates.mot")
        with open(mot_path, "w") as f:
            f.write(mot_text)
        mot = osim.Storage(mot_path)
        mot_in_degrees = mot.isInDegrees()
        model.getSimbodyEngine().convertDegreesToRadians(mot)
        mot_labels = [mot.getColumnLabels().get(i) for i in range(mot.getColumnLabels().getSize())]
        mot_worst = 0.0
        mot_compared = 0
        coordinate_set = model.getCoordinateSet()
        for k in range(mot.getSize()):
            data = mot.getStateVector(k).getData()
            for j, name in enumerate(mot_labels[1:]):
                if not coordinate_set.contains(name):
                    continue
                joint = coordinate_set.get(name).getJoint().getName()
                sto_value = rows[k][column_of(labels, f"/jointset/{joint}/{name}/value")]
                mot_worst = max(mot_worst, abs(data.get(j) - sto_value))
                mot_compared += 1
        log(".mot: in degrees", mot_in_degrees, "rows", mot.getSize(), "worst |mot rad - sto|", mot_worst)
        analyze = analyze_mot(model_path, mot_path, tmp, labels, rows)

    # Every state variable, as the model reads it back, against the number the file holds.
    worst = 0.0
    column = {label: i for i, label in enumerate(labels)}
    for k in range(traj.getSize()):
        state = traj.get(k)
        values = model.getStateVariableValues(state)
        assert state.getTime() == rows[k][0], (k, state.getTime(), rows[k][0])
        for i, name in enumerate(state_names):
            worst = max(worst, abs(values.get(i) - rows[k][column[name]]))
    log("worst |read - file| over every state variable:", worst)

    coordinates = model.getCoordinateSet()
    muscles = model.getMuscles()
    samples = []
    for index in SAMPLED_STATES:
        k = index % traj.getSize()
        state = traj.get(k)
        model.realizeDynamics(state)
        sample = {"index": k, "time": state.getTime(), "coordinates": {}, "speeds": {}, "muscles": {}}
        for i in range(coordinates.getSize()):
            c = coordinates.get(i)
            sample["coordinates"][c.getName()] = c.getValue(state)
            sample["speeds"][c.getName()] = c.getSpeedValue(state)
        for name in MUSCLES:
            m = muscles.get(name)
            sample["muscles"][name] = {
                "activation": m.getActivation(state),
                "fiber_length": m.getFiberLength(state),
                "tendon_force": m.getTendonForce(state),
            }
        samples.append(sample)

    write_fixture(
        "sto_roundtrip.json",
        {
            "opensim_version": osim.GetVersion(),
            "model": os.path.basename(model_path),
            "cli_args": CLI_ARGS,
            "read_with": "StatesTrajectory.createFromStatesStorage(model, Storage(file)), defaults "
            "(allowMissingColumns=False, allowExtraColumns=False, assemble=False); also createFromStatesStorage(model, path)",
            "state_variable_names": state_names,
            "n_states": traj.getSize(),
            "times": [traj.get(k).getTime() for k in range(traj.getSize())],
            "worst_read_minus_file": worst,
            "mot": {
                "cli_args": mot_args,
                "in_degrees": mot_in_degrees,
                "rows": mot.getSize(),
                "values_compared": mot_compared,
                "worst_radians_minus_sto": mot_worst,
                "analyze_tool": analyze,
            },
            "samples": samples,
        },
    )
    assert math.isfinite(worst) and worst == 0.0, worst


if __name__ == "__main__":
    main()
