"""SmoothSphereHalfSpaceForce contact as OpenSim 4.6 computes it, on two models of opensim-core (Apache License 2.0,
copied unchanged into tests/fixtures/opensim/contact/): its test's bouncing ball (OpenSim/Simulation/Test/
BouncingBall_SmoothSphereHalfSpace.osim: a 0.5 m sphere on a floor) and Moco's 2D walking example model
(OpenSim/Examples/Moco/example2DWalking/2D_gait.osim: two spheres under each foot on a floor, 18 muscles).

(a) forces: every SmoothSphereHalfSpaceForce's getRecordValues (force and torque about each body's origin, in
ground) with each body's pose and velocity, at seeded random states: the ball above, touching and in its floor,
approaching and separating, sliding below and above the transition velocity and spinning; the walker's feet over,
on and in the floor.
(b) forward: the ball dropped from 1 m and the ball launched sliding and spinning at 0.6 m, integrated by
OpenSim's Manager (Runge-Kutta-Merson) at accuracy 1e-9 for 1.5 s, every coordinate every 0.01 s.

Run: .venv-osim/bin/python scripts/reference/smooth_contact.py   # ~5 s -> tests/fixtures/opensim/smooth_contact.json
"""

import os
import random

import opensim as osim

from contact import forward
from osim_common import FIXTURE_DIR, bodies_at, coordinates, load_model, log, set_state, write_fixture

SEED = 20261220
BALL = os.path.join(FIXTURE_DIR, "contact", "BouncingBall_SmoothSphereHalfSpace.osim")
GAIT = os.path.join(FIXTURE_DIR, "contact", "2D_gait.osim")
ACCURACY = 1e-9


def records(model, state):
    """Every SmoothSphereHalfSpaceForce's record, in the ForceSet or the model's own components (2D_gait's)."""
    out = {}
    for c in model.getComponentsList():
        if c.getConcreteClassName() != "SmoothSphereHalfSpaceForce":
            continue
        f = osim.Force.safeDownCast(c)
        labels = f.getRecordLabels()
        values = f.getRecordValues(state)
        out[f.getName()] = [values.get(k) for k in range(labels.getSize())]
    return out


def state_at(model, state, q, u):
    set_state(model, state, q, u)
    return {"q": q, "u": u, "bodies": bodies_at(model, state), "forces": records(model, state)}


def ball_states(model, state, rng):
    names = [c.getName() for c in coordinates(model)]
    rows = []
    for _ in range(120):
        q = {n: rng.uniform(-3.0, 3.0) if n in ("ball_rx", "ball_ry", "ball_rz") else 0.0 for n in names}
        q.update({"ball_tx": rng.uniform(-1, 1), "ball_ty": rng.uniform(0.47, 0.52), "ball_tz": rng.uniform(-1, 1)})
        u = {n: rng.uniform(-2.0, 2.0) for n in names}
        if rng.random() < 0.3:
            u.update({"ball_tx": rng.uniform(-0.05, 0.05), "ball_tz": rng.uniform(-0.05, 0.05)})
        rows.append(state_at(model, state, q, u))
    return rows


def gait_states(model, state, rng):
    ranges = {
        "pelvis_tilt": (-0.1, 0.1), "pelvis_tx": (-0.5, 0.5), "pelvis_ty": (0.9, 0.95),
        "hip_flexion_l": (-0.15, 0.15), "hip_flexion_r": (-0.15, 0.15), "knee_angle_l": (-0.15, 0.0),
        "knee_angle_r": (-0.15, 0.0), "ankle_angle_l": (-0.2, 0.2), "ankle_angle_r": (-0.2, 0.2), "lumbar": (-0.2, 0.2),
    }
    rows = []
    for _ in range(60):
        q = {n: rng.uniform(*r) for n, r in ranges.items()}
        u = {n: rng.uniform(-1.5, 1.5) for n in ranges}
        rows.append(state_at(model, state, q, u))
    return rows


def main():
    rng = random.Random(SEED)
    ball, ball_state = load_model(BALL)
    gait, gait_state = load_model(GAIT)
    forces = {"ball": ball_states(ball, ball_state, rng), "gait": gait_states(gait, gait_state, rng)}
    for key, rows in forces.items():
        acting = sum(1 for r in rows for v in r["forces"].values() if abs(v[1]) > 1.0)
        log(f"{key}: {len(rows)} states, {acting} forces above 1 N (y)")
    dropped = forward(ball, {"ball_ty": 1.0}, 1.5, {})
    sliding = forward(ball, {"ball_ty": 0.49}, 1.5, {"ball_tx": 1.0, "ball_tz": -0.4, "ball_ry": 2.0})
    log(f"dropped ball at 1.5 s: {dropped['rows'][-1]}")
    log(f"sliding ball at 1.5 s: {sliding['rows'][-1]}")
    write_fixture(
        "smooth_contact.json",
        {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/smooth_contact.py", "seed": SEED,
         "accuracy": ACCURACY, "forces": forces, "forward": {"ball": dropped, "sliding_ball": sliding}},
    )


if __name__ == "__main__":
    main()
