"""RigidTendonMuscle states as OpenSim 4.6 computes them -> tests/fixtures/opensim/rigid_tendon.json.

Usage: .venv-osim/bin/python scripts/reference/rigid_tendon.py path/to/opensim-core
       (a checkout of github.com/opensim-org/opensim-core; its block model below, Apache License 2.0)

Model: Applications/CMC/tests/resources/block_hanging_RigidTendonMuscle.osim (a 1 kg block on a vertical slider,
hung from the ground by one RigidTendonMuscle with the class's default curves), as the file is and with the
muscle's pennation_angle_at_optimal set to 0.3 rad (`pennated`). States: block_ty uniform in [-0.5, -0.15] m
(the MTU from 0.05 to 0.4 m: slack below 0.1), its speed uniform in [-2.5, 2.5] m/s (the normalized speed past
the force-velocity curve's ends at +-1), the control uniform in [0, 1]; then realizeDynamics (computeActuation)
and the muscle's getters.
"""

import random
import sys

import opensim as osim
from osim_common import log, set_muscle_control, write_fixture

SEED = 2012
MODEL = "Applications/CMC/tests/resources/block_hanging_RigidTendonMuscle.osim"
PER_VARIANT = 60
VARIANTS = {"as_file": None, "pennated": 0.3}


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    rng = random.Random(SEED)
    states = []
    for variant, pennation in VARIANTS.items():
        osim.Logger.setLevelString("error")
        model = osim.Model(f"{sys.argv[1]}/{MODEL}")
        m = model.getMuscles().get(0)
        if pennation is not None:
            m.setPennationAngleAtOptimalFiberLength(pennation)
        initial = model.initSystem()
        c = model.getCoordinateSet().get("block_ty")
        for _ in range(PER_VARIANT):
            s = osim.State(initial)
            c.setValue(s, rng.uniform(-0.5, -0.15), False)
            c.setSpeedValue(s, rng.uniform(-2.5, 2.5))
            control = rng.uniform(0.0, 1.0)
            set_muscle_control(model, m, s, control)
            model.realizeDynamics(s)
            states.append({
                "variant": variant,
                "pennation_angle_at_optimal": m.getPennationAngleAtOptimalFiberLength(),
                "control": control,
                "mtu_length": m.getLength(s),
                "mtu_speed": m.getLengtheningSpeed(s),
                "activation": m.getActivation(s),
                "tendon_force": m.getTendonForce(s),
                "active_fiber_force": m.getActiveFiberForce(s),
                "passive_fiber_force": m.getPassiveFiberForce(s),
                "fiber_length": m.getFiberLength(s),
                "pennation_angle": m.getPennationAngle(s),
                "fiber_velocity": m.getFiberVelocity(s),
                "active_force_length_multiplier": m.getActiveForceLengthMultiplier(s),
                "passive_force_multiplier": m.getPassiveForceMultiplier(s),
                "force_velocity_multiplier": m.getForceVelocityMultiplier(s),
            })
        log(f"{variant}: {PER_VARIANT} states")
    write_fixture("rigid_tendon.json", {
        "opensim_version": osim.GetVersion(),
        "generator": "scripts/reference/rigid_tendon.py",
        "source": MODEL,
        "states": states,
    })


if __name__ == "__main__":
    main()
