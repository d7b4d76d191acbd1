"""OpenSim 4.6's forward dynamics of models with massless moving bodies -> tests/fixtures/opensim/massless.json and
tests/fixtures/opensim/massless/{gimbal_pendulum,massless_cart}.osim (written here).

Usage: .venv-osim/bin/python scripts/reference/massless.py   (~1 min)

Simbody takes a body of no mass as it is wherever the bodies it carries keep the mass matrix regular. Cases, each
from its default state (OpenSim's assembly) under gravity, integrator accuracy 1e-8, coordinates every 0.01 s:
- gimbal_pendulum (the generator's own): a massless gimbal on a ground pin about z, a 1 kg rod on a pin about x
  below it (a universal joint made of two pins and the massless body between them), from (0.6, 0.4) rad, 2 s;
- massless_cart (the generator's own): a massless cart on a ground slider along x, a 1 kg pendulum pinned to it,
  from 0.8 rad, 2 s: with nothing pushing the cart the pendulum's centre of mass falls straight down;
- walker: opensim-core's Bindings/Java/Matlab/WalkerModel.osim (a 3.0 document: its Pelvis_massless between the
  platform's and the pelvis's sliders; contact spheres, HuntCrossleyForces, CoordinateLimitForces), 1 s;
OpenSim refuses a massless body at the end of a moving joint when it builds the model (Model::finalizeConnections:
"... is massless but not internal and not welded to a massful body"): that message is recorded from the gimbal
model with its rod's mass set to 0. (Models whose bodies are all massless, BothLegs22's, or whose massless 6-dof
leaves carry nothing, constraintTest_ikOnly's load cells, get past that check and fail at realizeAcceleration:
"Matrix is singular so can't be inverted".)
"""

import os

import opensim as osim
from osim_common import FIXTURE_DIR, log, write_fixture, write_model

ACCURACY = 1e-8
REPORT_DT = 0.01


def rod_body(name):
    return osim.Body(name, 1.0, osim.Vec3(0, -0.5, 0), osim.Inertia(0.02, 0.002, 0.025))


def gimbal(rod_mass=1.0):
    m = osim.Model()
    m.setName("gimbal_pendulum")
    g = osim.Body("gimbal", 0.0, osim.Vec3(0), osim.Inertia(0, 0, 0))
    rod = rod_body("rod")
    rod.setMass(rod_mass)
    m.addBody(g)
    m.addBody(rod)
    m.addJoint(osim.PinJoint("yaw", m.getGround(), osim.Vec3(0), osim.Vec3(0), g, osim.Vec3(0), osim.Vec3(0)))
    # The second pin's z along the gimbal's x: both offset frames turned -90 deg about y.
    turn = osim.Vec3(0, -1.5707963267948966, 0)
    pin = osim.PinJoint("pitch", g, osim.Vec3(0), turn, rod, osim.Vec3(0), turn)
    m.addJoint(pin)
    m.finalizeConnections()
    cs = m.getCoordinateSet()
    cs.get("yaw_coord_0").setDefaultValue(0.6)
    cs.get("pitch_coord_0").setDefaultValue(0.4)
    return m


def cart():
    m = osim.Model()
    m.setName("massless_cart")
    c = osim.Body("cart", 0.0, osim.Vec3(0), osim.Inertia(0, 0, 0))
    p = rod_body("pendulum")
    m.addBody(c)
    m.addBody(p)
    m.addJoint(osim.SliderJoint("rail", m.getGround(), osim.Vec3(0), osim.Vec3(0), c, osim.Vec3(0), osim.Vec3(0)))
    m.addJoint(osim.PinJoint("hinge", c, osim.Vec3(0), osim.Vec3(0), p, osim.Vec3(0), osim.Vec3(0)))
    m.finalizeConnections()
    m.getCoordinateSet().get("hinge_coord_0").setDefaultValue(0.8)
    return m


def written(model, filename):
    path = os.path.join(FIXTURE_DIR, filename)
    model.printToXML(path)
    with open(path, encoding="utf-8") as f:
        return write_model(filename, f.read())


def forward(model, state, duration):
    cs = model.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(ACCURACY)
    manager.initialize(state)
    rows = []
    for k in range(round(duration / REPORT_DT) + 1):
        t = k * REPORT_DT
        if k > 0:
            state = manager.integrate(t)
        rows.append([t] + [cs.get(i).getValue(state) for i in range(cs.getSize())])
    return {"columns": ["time"] + names, "rows": rows}


def loaded(filename):
    osim.Logger.setLevelString("error")
    model = osim.Model(os.path.join(FIXTURE_DIR, filename))
    return model, model.initSystem()


def leaf_message():
    """What OpenSim says of a massless body at the end of a moving joint (the gimbal model, its rod of no mass)."""
    try:
        gimbal(rod_mass=0.0).initSystem()
    except Exception as e:  # OpenSim's exception, from Model::finalizeConnections
        return str(e)
    raise RuntimeError("a model with a massless leaf body was built")


def main():
    cases = {}
    for name, make, duration in (("gimbal_pendulum", gimbal, 2.0), ("massless_cart", cart, 2.0)):
        model, state = written(make(), f"massless/{name}.osim")
        cases[name] = {"model": f"massless/{name}.osim", **forward(model, state, duration)}
        log(name, "done")
    for name, filename, duration in (
        ("walker", "massless/WalkerModel.osim", 1.0),
    ):
        model, state = loaded(filename)
        cases[name] = {"model": filename, **forward(model, state, duration)}
        log(name, "done")
    message = leaf_message()
    log("leaf:", message)
    write_fixture(
        "massless.json",
        {"opensim_version": osim.GetVersionAndDate(), "leaf_message": message, "cases": cases},
    )


if __name__ == "__main__":
    main()
