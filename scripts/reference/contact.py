"""HuntCrossleyForce contact as OpenSim 4.6 computes it, on two models of opensim-core (Apache License 2.0, copied
into tests/fixtures/opensim/contact/): the bouncing ball of its tests (OpenSim/Simulation/Test/
BouncingBall_HuntCrossley.osim, a Version 20001 document: a ContactSphere on a ContactHalfSpace floor) and the
Python example's dynamic walker (Bindings/Python/examples/dynamic_walker_example_model.osim: six sphere contacts on
a tilted platform half-space, CoordinateLimitForces at the knees and hips).

(a) forces: every HuntCrossleyForce's getRecordValues (force and torque about each body's origin, in ground) at
states penetrating and not, approaching and separating, sliding below and above the transition velocity, with
each body's pose and velocity in ground, so the force law is compared alone.
(b) forward: the ball dropped 0.5 m from rest, the ball sliding and spinning on its floor (initial speeds), and
the walker from its default pose lifted clear of the platform at rest, integrated by OpenSim's Manager
(Runge-Kutta-Merson) at accuracy 1e-9, every coordinate every 0.01 s. (The walker's own default state starts its
right foot 6.6 cm into the platform at 2 m/s, a 17 kN force on a 0.1 kg shank: the project's fixed steps do not
follow OpenSim's there.)

(c) spheres: a model of the script's own (contact/contact_spheres.osim): three free balls and a tilted floor in
one HuntCrossleyForce of two ContactParameters of different stiffness, dissipation and friction (a sphere on the
floor, two spheres on each other and on a third), at random states where they overlap: sphere-sphere pairs,
unequal materials (the contact point moved toward the softer surface, the harmonic friction), the set's sweep
order and Simbody's stop at the first contact whose normal force is not positive.

Run: .venv-osim/bin/python scripts/reference/contact.py   # ~1 min -> tests/fixtures/opensim/contact.json
"""

import os
import random

import opensim as osim

from osim_common import (
    FIXTURE_DIR,
    bodies_at,
    contact_parameters,
    coordinates,
    free_coordinates,
    integrate_coordinates,
    load_model,
    log,
    record_values,
    set_state,
    write_fixture,
    write_model,
)

SEED = 20261218
BALL = os.path.join(FIXTURE_DIR, "contact", "BouncingBall_HuntCrossley.osim")
WALKER = os.path.join(FIXTURE_DIR, "contact", "dynamic_walker_example_model.osim")
ACCURACY = 1e-9


def contact_records(model, state):
    out = {}
    fs = model.getForceSet()
    for i in range(fs.getSize()):
        f = fs.get(i)
        if f.getConcreteClassName() != "HuntCrossleyForce":
            continue
        out[f.getName()] = record_values(f, state)
    return out


def state_at(model, state, q, u):
    set_state(model, state, q, u)
    return {"q": q, "u": u, "bodies": bodies_at(model, state), "forces": contact_records(model, state)}


def ball_states(model, state):
    names = [c.getName() for c in coordinates(model)]
    rows = []
    for ty in (0.6, 0.499, 0.49, 0.47, 0.42):
        for uty in (-1.0, 0.0, 0.5, 2.0):
            for utx in (0.0, 0.04, 0.3):
                for urz in (0.0, 3.0):
                    q = {n: 0.0 for n in names}
                    u = {n: 0.0 for n in names}
                    q.update({"ball_ty": ty, "ball_tx": 0.2, "ball_rz": 0.3, "ball_rx": -0.1})
                    u.update({"ball_ty": uty, "ball_tx": utx, "ball_rz": urz, "ball_tz": -0.02})
                    rows.append(state_at(model, state, q, u))
    return rows


def walker_states(model, state, rng):
    ranges = {
        "Pelvis_rz": (-0.2, 0.2), "Pelvis_tx": (0.0, 1.0), "Pelvis_ty": (0.86, 1.02),
        "LHip_rz": (-0.7, 0.7), "RHip_rz": (-0.7, 0.7), "LKnee_rz": (-1.2, 0.1), "RKnee_rz": (-1.2, 0.1),
    }
    rows = []
    for _ in range(60):
        q = {n: rng.uniform(*r) for n, r in ranges.items()}
        u = {n: rng.uniform(-2.0, 2.0) for n in ranges}
        rows.append(state_at(model, state, q, u))
    return rows


def forward(model, q, duration, u=None):
    """From the model's default state with coordinates q and speeds u (None: the model's default speeds)."""
    state = model.initSystem()
    for c in coordinates(model):
        if c.getName() in q:
            c.setValue(state, q[c.getName()], False)
    if u is not None:
        for c in coordinates(model):
            c.setSpeedValue(state, u.get(c.getName(), 0.0))
    columns, rows, state = integrate_coordinates(model, state, duration, ACCURACY)
    speeds = {c.getName(): c.getSpeedValue(state) for c in coordinates(model)} if u is None else u
    return {"initial": q, "speeds": speeds, "columns": columns, "rows": rows}


SPHERES = os.path.join("contact", "contact_spheres.osim")


def spheres_xml():
    def ball(name, mass, com):
        return f"""<Body name="{name}"><mass>{mass}</mass><mass_center>{com}</mass_center>
          <inertia>0.02 0.03 0.025 0.001 -0.002 0.0015</inertia></Body>"""

    def free(name):
        coords = free_coordinates(name)
        return f"""<FreeJoint name="{name}_free"><socket_parent_frame>/ground</socket_parent_frame>
          <socket_child_frame>/bodyset/{name}</socket_child_frame><coordinates>{coords}</coordinates></FreeJoint>"""

    def sphere(name, frame, location, radius):
        return f"""<ContactSphere name="{name}"><socket_frame>{frame}</socket_frame><location>{location}</location>
          <orientation>0.3 -0.2 0.1</orientation><radius>{radius}</radius></ContactSphere>"""

    parameters = (
        contact_parameters("HuntCrossleyForce", "floor sa", "200000", "1.5", "0.9", "0.5", "0.2")
        + contact_parameters("HuntCrossleyForce", "sb sc", "30000", "0.4", "0.6", "0", "0.05")
    )
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="contact_spheres">
    <gravity>0 -9.80665 0</gravity>
    <BodySet><objects>{ball("a", 1.5, "0.01 0 0")}{ball("b", 0.8, "0 0.02 0")}{ball("c", 2.0, "0 0 -0.01")}</objects></BodySet>
    <JointSet><objects>{free("a")}{free("b")}{free("c")}</objects></JointSet>
    <ForceSet><objects>
      <HuntCrossleyForce name="contact">
        <HuntCrossleyForce::ContactParametersSet name="contact_parameters"><objects>{parameters}
        </objects></HuntCrossleyForce::ContactParametersSet>
        <transition_velocity>0.05</transition_velocity>
      </HuntCrossleyForce>
    </objects></ForceSet>
    <ContactGeometrySet><objects>
      <ContactHalfSpace name="floor"><socket_frame>/ground</socket_frame><location>0 0.01 0</location>
        <orientation>0.05 0 -1.45</orientation></ContactHalfSpace>
      {sphere("sa", "/bodyset/a", "0.02 -0.01 0", 0.1)}{sphere("sb", "/bodyset/b", "0 0 0.03", 0.07)}{sphere("sc", "/bodyset/c", "-0.01 0.02 0", 0.12)}
    </objects></ContactGeometrySet>
  </Model>
</OpenSimDocument>
"""


def spheres_states(model, state, rng):
    """Random states with the balls near one another and the floor: most pairs overlapping by up to 2 cm."""
    rows = []
    names = [c.getName() for c in coordinates(model)]
    while len(rows) < 120:
        q = {n: rng.uniform(-3.0, 3.0) if n.endswith(("rx", "ry", "rz")) else 0.0 for n in names}
        u = {n: rng.uniform(-1.5, 1.5) for n in names}
        ax, az = rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)
        q.update({"a_tx": ax, "a_ty": rng.uniform(0.06, 0.13), "a_tz": az})
        bx, by, bz = ax + rng.uniform(-0.2, 0.2), rng.uniform(0.15, 0.45), az + rng.uniform(-0.2, 0.2)
        q.update({"b_tx": bx, "b_ty": by, "b_tz": bz})
        d = [rng.gauss(0, 1) for _ in range(3)]
        n = sum(x * x for x in d) ** 0.5
        reach = 0.19 - rng.uniform(0.0, 0.03)
        q.update({"c_tx": bx + reach * d[0] / n, "c_ty": by + reach * d[1] / n, "c_tz": bz + reach * d[2] / n})
        rows.append(state_at(model, state, q, u))
    return rows


def main():
    rng = random.Random(SEED)
    ball, ball_state = load_model(BALL)
    walker, walker_state = load_model(WALKER)
    spheres, spheres_state = write_model(SPHERES, spheres_xml())
    forces = {"ball": ball_states(ball, ball_state), "walker": walker_states(walker, walker_state, rng),
              "spheres": spheres_states(spheres, spheres_state, rng)}
    log(f"{len(forces['ball'])} ball states, {len(forces['walker'])} walker states, {len(forces['spheres'])} spheres")
    ball_run = forward(ball, {"ball_ty": 1.0, "ball_tx": 0.0}, 1.5, {})
    sliding = forward(ball, {"ball_ty": 0.6}, 1.5, {"ball_tx": 1.0, "ball_tz": -0.4, "ball_ry": 2.0})
    log(f"sliding ball at 1.5 s: {sliding['rows'][-1]}")
    log(f"ball at 1.5 s: {ball_run['rows'][-1]}")
    walker_q = {c.getName(): c.getDefaultValue() for c in coordinates(walker)}
    walker_q["Pelvis_ty"] = 1.04
    walker_run = forward(walker, walker_q, 2.0, {})
    log(f"walker at 2 s: {walker_run['rows'][-1]}")
    write_fixture(
        "contact.json",
        {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/contact.py", "seed": SEED,
         "accuracy": ACCURACY, "forces": forces, "forward": {"ball": ball_run, "sliding_ball": sliding, "walker": walker_run}},
    )


if __name__ == "__main__":
    main()
