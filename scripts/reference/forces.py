"""PointToPointSpring, BushingForce, Ligament and PathSpring as OpenSim 4.6 computes them, on models of opensim-core
(Apache License 2.0, copied unchanged into tests/fixtures/opensim/forces/): OpenSim/Simulation/Test's
BushingForceModel_30000.osim and BushingForceOffsetModel_30000.osim (a ball on a slider held by a bushing, its
frames offset and turned in the second), bouncing_block_30000.osim (a PointToPointSpring and a BushingForce on a
free block and a two-link leg), Applications/Scale/tests/resources' toyLigamentModel.osim and
std_toyLigamentModelScaled.osim (two blocks on a pin, four Ligaments of a SimmSpline curve); and a model of the
script's own (forces/forces_synthetic.osim): a pendulum on a spring, a hand on a ball joint held by a bushing of
turned, offset frames with every stiffness and damping set, a PathSpring over a wrap cylinder and a Ligament of
OpenSim's default curve.

(a) states: at seeded random coordinates and speeds, every body's pose and velocity in ground and each force's
values: a PointToPointSpring's and a BushingForce's getRecordValues (forces on each body: a spring's force and its
point in ground, a bushing's force and torque about each body's origin, in ground); a Ligament's and a PathSpring's
length, lengthening speed, tension and computeMomentArm about every coordinate.
(b) forward: 1 s from rest, every coordinate every 0.01 s (OpenSim's Manager, Runge-Kutta-Merson, accuracy 1e-9):
both bushing models from their default state; the toy ligament models with the free block's six coordinates
locked and the pin started at 0.6 rad; the synthetic model from its default state; bouncing_block_30000 without its
two PointOnLineConstraints (which the project does not compute) and its HuntCrossleyForce (a 1e8 stiffness beyond
the project's fixed steps): the block and its two-link leg falling from their default state, the spring (2000 N/m)
swinging the knee, the hip bushing acting (the knee stays inside its CoordinateLimitForce's range).

Run: .venv-osim/bin/python scripts/reference/forces.py   # ~1 min -> tests/fixtures/opensim/forces.json
"""

import os
import random
import re
import tempfile

import opensim as osim

from geometry_models import body, joint, path_point, path_wraps, wrap_object
from osim_common import (
    FIXTURE_DIR,
    bodies_at,
    coordinates,
    frame,
    integrate_coordinates,
    load_model,
    log,
    record_values,
    set_state,
    write_fixture,
    write_model,
)

SEED = 20261219
ACCURACY = 1e-9
DIR = os.path.join(FIXTURE_DIR, "forces")
SYNTHETIC = os.path.join("forces", "forces_synthetic.osim")


def synthetic_xml():
    bodies = [
        body(
            "arm",
            1.2,
            "0.01 -0.25 0.02",
            "0.03 0.005 0.028 0.001 -0.0005 0.0008",
            wrap_object("WrapCylinder", "arm_cyl", "0 -0.15 0", "0 0 0", "all", "<radius>0.04</radius><length>0.2</length>"),
        ),
        body("hand", 0.5, "0.005 -0.06 -0.01", "0.002 0.001 0.0022 0.0001 0 -0.0002"),
    ]
    joints = [
        joint("PinJoint", "shoulder", "ground", "arm", [("arm_q", 0.4, -3, 3)], ("0 1.2 0", "0 0 0"), ("0 0 0", "0 0 0")),
        joint(
            "BallJoint",
            "wrist",
            "arm",
            "hand",
            [("hand_rx", 0.2, -2, 2), ("hand_ry", -0.3, -2, 2), ("hand_rz", 0.1, -2, 2)],
            ("0 -0.5 0", "0 0 0"),
            ("0 0.02 0", "0 0 0"),
        ),
    ]
    spring = """
        <PointToPointSpring name="arm_spring">
          <socket_body1>/ground</socket_body1>
          <socket_body2>/bodyset/arm</socket_body2>
          <point1>0.3 1.25 0.1</point1>
          <point2>0.02 -0.4 0.03</point2>
          <stiffness>150</stiffness>
          <rest_length>0.2</rest_length>
        </PointToPointSpring>"""
    bushing = f"""
        <BushingForce name="wrist_bushing">
          <socket_frame1>arm_bushing</socket_frame1>
          <socket_frame2>hand_bushing</socket_frame2>
          <frames>{frame("arm_bushing", "/bodyset/arm", "0.01 -0.5 0.02", "0.1 -0.2 0.3")}{frame("hand_bushing", "/bodyset/hand", "0 0.03 -0.01", "-0.1 0.05 0.2")}
          </frames>
          <rotational_stiffness>8 10 12</rotational_stiffness>
          <translational_stiffness>2000 2500 3000</translational_stiffness>
          <rotational_damping>0.2 0.3 0.1</rotational_damping>
          <translational_damping>5 6 7</translational_damping>
        </BushingForce>"""
    path_spring = f"""
        <PathSpring name="arm_path_spring">
          <GeometryPath name="path">
            <PathPointSet><objects>
                <PathPoint name="ps-P1"><socket_parent_frame>/ground</socket_parent_frame><location>-0.12 1.25 0.01</location></PathPoint>{path_point("ps-P2", "arm", "0.06 -0.35 0")}
            </objects></PathPointSet>{path_wraps(("arm_path_spring", "arm_cyl", "hybrid"))}
          </GeometryPath>
          <resting_length>0.3</resting_length>
          <stiffness>400</stiffness>
          <dissipation>0.5</dissipation>
        </PathSpring>"""
    ligament = f"""
        <Ligament name="hand_ligament">
          <GeometryPath name="path">
            <PathPointSet><objects>{path_point("lig-P1", "arm", "0.03 -0.3 0.02")}{path_point("lig-P2", "hand", "0.02 -0.1 0.03")}
            </objects></PathPointSet>
          </GeometryPath>
          <resting_length>0.27</resting_length>
          <pcsa_force>300</pcsa_force>
        </Ligament>"""
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="forces_synthetic">
    <gravity>0 -9.80665 0</gravity>
    <BodySet><objects>{"".join(bodies)}</objects></BodySet>
    <JointSet><objects>{"".join(joints)}</objects></JointSet>
    <ForceSet><objects>{spring}{bushing}{path_spring}{ligament}
    </objects></ForceSet>
  </Model>
</OpenSimDocument>
"""


def force_values(model, state):
    out = {}
    fs = model.getForceSet()
    for i in range(fs.getSize()):
        f = fs.get(i)
        kind = f.getConcreteClassName()
        if kind in ("PointToPointSpring", "BushingForce"):
            out[f.getName()] = record_values(f, state)
        elif kind in ("Ligament", "PathSpring"):
            g = osim.Ligament.safeDownCast(f) if kind == "Ligament" else osim.PathSpring.safeDownCast(f)
            path = g.getPath()
            arms = {}
            for c in coordinates(model):
                if c.getLocked(state):
                    continue
                arms[c.getName()] = path.computeMomentArm(state, c)
            out[f.getName()] = {
                "length": path.getLength(state),
                "speed": path.getLengtheningSpeed(state),
                "tension": g.getTension(state),
                "moment_arms": arms,
            }
    return out


def states(model, state, rng, n, ranges, speed):
    rows = []
    for _ in range(n):
        q = {c.getName(): rng.uniform(*ranges.get(c.getName(), (-0.5, 0.5))) for c in coordinates(model)}
        u = {c.getName(): rng.uniform(-speed, speed) for c in coordinates(model)}
        set_state(model, state, q, u)
        rows.append({"q": q, "u": u, "bodies": bodies_at(model, state), "forces": force_values(model, state)})
    return rows


def forward(path, q, locked, duration):
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    for c in coordinates(model):
        if c.getName() in locked:
            c.set_locked(True)
    state = model.initSystem()
    for c in coordinates(model):
        if c.getName() in q:
            c.setValue(state, q[c.getName()], False)
    columns, rows, _ = integrate_coordinates(model, state, duration, ACCURACY)
    return {"initial": q, "locked": sorted(locked), "columns": columns, "rows": rows}


TOY_ROOT = ["grd_block_xRotation", "grd_block_yRotation", "grd_block_zRotation",
            "grd_block_xTranslation", "grd_block_yTranslation", "grd_block_zTranslation"]


def strip_block(xml):
    """bouncing_block_30000 without its PointOnLineConstraints and HuntCrossleyForce (tests strip them alike)."""
    xml = re.sub(r"<PointOnLineConstraint[\s\S]*?</PointOnLineConstraint>", "", xml)
    return re.sub(r"<HuntCrossleyForce[\s\S]*?</HuntCrossleyForce>", "", xml)


def main():
    rng = random.Random(SEED)
    write_model(SYNTHETIC, synthetic_xml())
    models = {
        "BushingForceModel_30000.osim": ({"ball_h": (-1.5, 1.5)}, 3.0, 20),
        "BushingForceOffsetModel_30000.osim": ({"ball_h": (-1.5, 1.5)}, 3.0, 20),
        "bouncing_block_30000.osim": ({"yTranslation": (0.5, 1.5), "pin1_rot": (-1, 1), "pin2_rot": (-2, 0)}, 2.0, 30),
        "toyLigamentModel.osim": ({"jnt1_coord_0": (-1.2, 1.2)}, 2.0, 30),
        "std_toyLigamentModelScaled.osim": ({"jnt1_coord_0": (-1.2, 1.2)}, 2.0, 30),
        "forces_synthetic.osim": ({"arm_q": (-1.5, 1.5), "hand_rx": (-0.8, 0.8), "hand_ry": (-0.8, 0.8),
                                   "hand_rz": (-0.8, 0.8)}, 3.0, 60),
    }
    out_states = {}
    for name, (ranges, speed, n) in models.items():
        model, state = load_model(os.path.join(DIR, name))
        out_states[name] = states(model, state, rng, n, ranges, speed)
        log(f"{name}: {n} states")
    runs = {
        "BushingForceModel_30000.osim": forward(os.path.join(DIR, "BushingForceModel_30000.osim"), {}, [], 1.0),
        "BushingForceOffsetModel_30000.osim": forward(os.path.join(DIR, "BushingForceOffsetModel_30000.osim"), {}, [], 1.0),
        "toyLigamentModel.osim": forward(os.path.join(DIR, "toyLigamentModel.osim"), {"jnt1_coord_0": 0.6}, TOY_ROOT, 1.0),
        "std_toyLigamentModelScaled.osim": forward(
            os.path.join(DIR, "std_toyLigamentModelScaled.osim"), {"jnt1_coord_0": 0.6}, TOY_ROOT, 1.0),
        "forces_synthetic.osim": forward(os.path.join(FIXTURE_DIR, SYNTHETIC), {}, [], 1.0),
    }
    with open(os.path.join(DIR, "bouncing_block_30000.osim"), encoding="utf-8") as f:
        block = strip_block(f.read())
    with tempfile.NamedTemporaryFile("w", suffix=".osim", delete=False) as f:
        f.write(block)
    try:
        runs["bouncing_block_30000.osim"] = forward(f.name, {}, [], 1.0)
    finally:
        os.unlink(f.name)
    for name, run in runs.items():
        log(f"{name} at 1 s: {run['rows'][-1]}")
    write_fixture(
        "forces.json",
        {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/forces.py", "seed": SEED,
         "accuracy": ACCURACY, "states": out_states, "forward": runs},
    )


if __name__ == "__main__":
    main()
