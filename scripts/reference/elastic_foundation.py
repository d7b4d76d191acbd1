"""ElasticFoundationForce (mesh contact) as OpenSim 4.6 computes it, on models of opensim-core (Apache License 2.0,
copied into tests/fixtures/opensim/contact/ with their mesh files): the bouncing ball of its tests
(OpenSim/Simulation/Test/BouncingBallModelEF.osim, a Version 20200 document: ContactMesh sphere.obj, radius 0.5 m, on
a ContactHalfSpace floor) and the controller example's tug of war (OpenSim/Examples/ControllerExample/
tugOfWar_model_ThelenOnly.osim, Version 30000: the block's ContactMesh blockRemesh192.obj on the floor), written
here with its two muscles' appliesForce false (contact/tug_of_war_block_EF.osim, OpenSim 4.6's layout); its tools'
test of mesh-on-mesh contact (OpenSim/Tools/Test/visualize_contacts.osim, Version 30517: sphere.vtp on the ground
and on a free ball); and two models of the script's own: the block mesh on a ContactSphere fixed to the ground
(contact/block_on_sphere_EF.osim) and sphere.vtp on a free ball dropped onto sphere.vtp on the ground
(contact/mesh_on_mesh_EF.osim).

(a) forces: the ElasticFoundationForce's getRecordValues (force and torque about each body's origin, in ground) at
states in and out of contact, approaching and separating, sliding below and above the transition velocity, with
each body's pose and velocity in ground, so the force law is compared alone.
(b) forward: the ball dropped 0.1 m onto its floor, the block dropped 1 cm while sliding and turning on its floor,
the block dropped onto the sphere off its top, and the ball mesh dropped onto the ground's mesh off its top,
integrated by OpenSim's Manager (Runge-Kutta-Merson) at
accuracy 1e-9, every coordinate and the force's record every 0.01 s.

Run: .venv-osim/bin/python scripts/reference/elastic_foundation.py   # ~1 min -> tests/fixtures/opensim/elastic_foundation.json
"""

import math
import os
import random

import opensim as osim

from osim_common import (
    FIXTURE_DIR,
    bodies_at,
    contact_parameters,
    coordinates,
    free_coordinates,
    load_model,
    log,
    record_values,
    set_state,
    write_fixture,
    write_model,
)

SEED = 20261218
BALL = os.path.join(FIXTURE_DIR, "contact", "BouncingBallModelEF.osim")
TUG = os.path.join(FIXTURE_DIR, "contact", "tugOfWar_model_ThelenOnly.osim")
BLOCK = os.path.join("contact", "tug_of_war_block_EF.osim")
ON_SPHERE = os.path.join("contact", "block_on_sphere_EF.osim")
VISUALIZE = os.path.join(FIXTURE_DIR, "contact", "visualize_contacts.osim")
ON_MESH = os.path.join("contact", "mesh_on_mesh_EF.osim")
ACCURACY = 1e-9


def elastic_records(model, state):
    out = {}
    fs = model.getForceSet()
    for i in range(fs.getSize()):
        f = fs.get(i)
        if f.getConcreteClassName() == "ElasticFoundationForce":
            out[f.getName()] = record_values(f, state)
    return out


def state_at(model, state, q, u):
    set_state(model, state, q, u)
    return {"q": q, "u": u, "bodies": bodies_at(model, state), "forces": elastic_records(model, state)}


def random_states(model, state, rng, count, heights, tilt, speed):
    """Random poses of the free body (its height in `heights`, turned up to `tilt` rad) and speeds up to `speed`."""
    names = [c.getName() for c in coordinates(model)]
    rows = []
    for _ in range(count):
        q = {n: 0.0 for n in names}
        u = {n: rng.uniform(-speed, speed) for n in names}
        for n in names:
            if n.endswith(("rx", "ry", "rz", "Rotation")):
                q[n] = rng.uniform(-tilt, tilt)
            elif n.endswith(("ty", "yTranslation")):
                q[n] = rng.uniform(*heights)
            else:
                q[n] = rng.uniform(-0.05, 0.05)
        # Slow slips, below the transition velocity, in a third of them.
        if rng.random() < 0.35:
            for n in names:
                u[n] *= 0.002
        rows.append(state_at(model, state, q, u))
    return rows


def block_model():
    """The tug of war with its muscles' appliesForce false, written in OpenSim 4.6's layout beside its mesh."""
    osim.Logger.setLevelString("error")
    tug = osim.Model(TUG)
    for i in range(tug.getMuscles().getSize()):
        tug.getMuscles().get(i).set_appliesForce(False)
    tug.setName("tug_of_war_block_EF")
    path = os.path.join(FIXTURE_DIR, BLOCK)
    tug.printToXML(path)
    model = osim.Model(path)
    return model, model.initSystem()


def on_sphere_xml():
    coords = free_coordinates("block")
    parameters = (
        contact_parameters("ElasticFoundationForce", "cube dome", "20000000", "0.5", "0.6", "0.4", "0.05")
    )
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="block_on_sphere_EF">
    <gravity>0 -9.80665 0</gravity>
    <BodySet><objects><Body name="block"><mass>20</mass><mass_center>0 0 0</mass_center>
      <inertia>0.0333 0.0333 0.0333 0 0 0</inertia></Body></objects></BodySet>
    <JointSet><objects><FreeJoint name="free"><socket_parent_frame>/ground</socket_parent_frame>
      <socket_child_frame>/bodyset/block</socket_child_frame><coordinates>{coords}</coordinates></FreeJoint></objects></JointSet>
    <ForceSet><objects>
      <ElasticFoundationForce name="contact">
        <ElasticFoundationForce::ContactParametersSet name="contact_parameters"><objects>{parameters}
        </objects></ElasticFoundationForce::ContactParametersSet>
        <transition_velocity>0.05</transition_velocity>
      </ElasticFoundationForce>
    </objects></ForceSet>
    <ContactGeometrySet><objects>
      <ContactSphere name="dome"><socket_frame>/ground</socket_frame><location>0.02 -0.5 0.01</location>
        <orientation>0.3 0 0.2</orientation><radius>0.5</radius></ContactSphere>
      <ContactMesh name="cube"><socket_frame>/bodyset/block</socket_frame><location>0.001 -0.002 0</location>
        <orientation>0.05 -0.1 0.02</orientation><filename>blockRemesh192.obj</filename></ContactMesh>
    </objects></ContactGeometrySet>
  </Model>
</OpenSimDocument>
"""


def mesh_on_mesh_xml():
    coords = free_coordinates("ball")
    parameters = (
        contact_parameters("ElasticFoundationForce", "dome", "2000000", "0.5", "0.5", "0.3", "0")
        + contact_parameters("ElasticFoundationForce", "shell", "1000000", "0.2", "0.4", "0.2", "0.05")
    )
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="mesh_on_mesh_EF">
    <gravity>0 -9.80665 0</gravity>
    <BodySet><objects><Body name="ball"><mass>1</mass><mass_center>0 0 0</mass_center>
      <inertia>0.1 0.1 0.1 0 0 0</inertia></Body></objects></BodySet>
    <JointSet><objects><FreeJoint name="free"><socket_parent_frame>/ground</socket_parent_frame>
      <socket_child_frame>/bodyset/ball</socket_child_frame><coordinates>{coords}</coordinates></FreeJoint></objects></JointSet>
    <ForceSet><objects>
      <ElasticFoundationForce name="contact">
        <ElasticFoundationForce::ContactParametersSet name="contact_parameters"><objects>{parameters}
        </objects></ElasticFoundationForce::ContactParametersSet>
        <transition_velocity>0.05</transition_velocity>
      </ElasticFoundationForce>
    </objects></ForceSet>
    <ContactGeometrySet><objects>
      <ContactMesh name="dome"><socket_frame>/ground</socket_frame><location>0 -0.5 0</location>
        <orientation>0.2 0.1 0</orientation><filename>sphere.vtp</filename></ContactMesh>
      <ContactMesh name="shell"><socket_frame>/bodyset/ball</socket_frame><location>0.01 0 -0.005</location>
        <orientation>0 0.3 0.1</orientation><filename>sphere.vtp</filename></ContactMesh>
    </objects></ContactGeometrySet>
  </Model>
</OpenSimDocument>
"""


def overlapping_states(model, state, rng, count, fixed, moving, offset):
    """Random states with the ball's mesh (centre `offset` in its body) `fixed`'s radius sum minus up to 6 cm from
    the ground mesh's centre `fixed` (both radius 0.5; some 2 cm apart)."""
    names = [c.getName() for c in coordinates(model)]
    ball = model.getBodySet().get(moving)
    rows = []
    for _ in range(count):
        q = {n: 0.0 for n in names}
        u = {n: rng.uniform(-1.0, 1.0) for n in names}
        if rng.random() < 0.35:
            for n in names:
                u[n] *= 0.002
        for n in names[:3]:
            q[n] = rng.uniform(-math.pi, math.pi)
        set_state(model, state, q, {n: 0.0 for n in names})
        x = ball.getTransformInGround(state)
        g0 = x.xformFrameVecToBase(osim.Vec3(*offset))
        g0 = [g0.get(k) + x.p().get(k) for k in range(3)]
        d = [rng.gauss(0, 1) for _ in range(3)]
        n = sum(v * v for v in d) ** 0.5
        gap = 1.0 - rng.uniform(-0.02, 0.06)
        target = [fixed[k] + gap * d[k] / n for k in range(3)]
        for k, name in enumerate(names[3:6]):
            q[name] = target[k] - g0[k]
        rows.append(state_at(model, state, q, u))
    return rows


def forward(model, q, u, duration):
    """From the model's default state with coordinates q and speeds u: every coordinate and the force's record
    every 0.01 s."""
    state = model.initSystem()
    for c in coordinates(model):
        if c.getName() in q:
            c.setValue(state, q[c.getName()], False)
    for c in coordinates(model):
        c.setSpeedValue(state, u.get(c.getName(), 0.0))
    model.assemble(state)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(ACCURACY)
    state.setTime(0.0)
    manager.initialize(state)
    rows = []
    forces = []
    for k in range(0, int(round(duration / 0.01)) + 1):
        if k > 0:
            state = manager.integrate(k * 0.01)
        model.realizeDynamics(state)
        rows.append([state.getTime()] + [c.getValue(state) for c in coordinates(model)])
        forces.append(elastic_records(model, state))
    columns = ["time"] + [c.getName() for c in coordinates(model)]
    return {"initial": q, "speeds": u, "columns": columns, "rows": rows, "forces": forces}


def main():
    rng = random.Random(SEED)
    ball, ball_state = load_model(BALL)
    block, block_state = block_model()
    dome, dome_state = write_model(ON_SPHERE, on_sphere_xml())
    visualize, visualize_state = load_model(VISUALIZE)
    shells, shells_state = write_model(ON_MESH, mesh_on_mesh_xml())
    forces = {
        "ball": random_states(ball, ball_state, rng, 80, (0.42, 0.52), math.pi, 2.0),
        "block": random_states(block, block_state, rng, 80, (-0.012, 0.004), 0.15, 1.0),
        "dome": random_states(dome, dome_state, rng, 80, (0.03, 0.06), 0.6, 1.0),
        "visualize": overlapping_states(visualize, visualize_state, rng, 60, (1.0, 2.0, 0.0), "ball", (1, 1, 0)),
    }
    acting = {k: sum(1 for r in v if any(x != 0 for rec in r["forces"].values() for x in rec.values()))
              for k, v in forces.items()}
    log(f"states with a force: {acting}")
    ball_run = forward(ball, {"ball_ty": 0.6}, {}, 1.5)
    log(f"ball at 1.5 s: {ball_run['rows'][-1]}")
    block_run = forward(block, {"blockToGround_yTranslation": 0.01},
                        {"blockToGround_xTranslation": 0.6, "blockToGround_zTranslation": -0.2,
                         "blockToGround_yRotation": 1.5}, 1.0)
    log(f"block at 1 s: {block_run['rows'][-1]}")
    dome_run = forward(dome, {"block_ty": 0.06, "block_tx": 0.03, "block_rz": 0.1},
                       {"block_tz": 0.1}, 1.0)
    log(f"block on the dome at 1 s: {dome_run['rows'][-1]}")
    shells_run = forward(shells, {"ball_ty": 0.52, "ball_tx": 0.08}, {"ball_tz": 0.2}, 1.0)
    log(f"ball on the mesh dome at 1 s: {shells_run['rows'][-1]}")
    write_fixture(
        "elastic_foundation.json",
        {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/elastic_foundation.py", "seed": SEED,
         "accuracy": ACCURACY, "forces": forces,
         "forward": {"ball": ball_run, "block": block_run, "dome": dome_run, "shells": shells_run}},
    )


if __name__ == "__main__":
    main()
