"""Schutte1993Muscle_Deprecated states as OpenSim 4.6 computes them -> tests/fixtures/opensim/schutte.json.

Usage: .venv-osim/bin/python scripts/reference/schutte.py path/to/opensim-core
       (a checkout of github.com/opensim-org/opensim-core; its two models below, Apache License 2.0)

Models: Applications/Analyze/tests/resources/BothLegs.osim (OpenSim 2.x, 93 Schutte1993Muscles with their curves in the file,
read by OpenSim 4.6 as Schutte1993Muscle_Deprecated) and OpenSim/Sandbox/TaskSpace/futureTaskSpace.osim (3.x, 7
Schutte1993Muscle_Deprecated with every curve at its default: the passive force is then the class's exponential).
Muscles in turn, each state from the initial state with the unlocked coordinates uniform in their ranges, speeds 0:
  equilibrium: activation uniform in [0, 1], Model.equilibrateMuscles (computeIsometricForce; the fiber length
               recorded), then the fiber times (1 + uniform(-2%, 2%));
  uniform:     the fiber uniform in [0.5, 1.6] L_opt (no shorter than 1.0001 times the muscle's width);
  slack:       the tendon slack: the fiber's length along the tendon (MTU length - L_slack) (1 + uniform(0, 5%));
  at_width:    a pennated fiber at its width (pennation 90 deg: computeActuation's branch that moves the fiber with
               the MTU), coordinate speeds uniform in [-1, 1] rad/s.
Then setActivation, the fiber_length state, the excitation (uniform in [0, 1]) as the muscle's control,
realizeDynamics (computeActuation) and the getters; for futureTaskSpace also realizeAcceleration and both state
derivatives (BothLegs' mass matrix is singular at every pose, so it has none). OpenSim's Python package does not wrap the class,
so the properties are read through getPropertyByName.
"""

import math
import random
import sys

import opensim as osim
from osim_common import log, set_muscle_control, write_fixture

SEED = 1993
MODELS = {
    "BothLegs": "Applications/Analyze/tests/resources/BothLegs.osim",
    "futureTaskSpace": "OpenSim/Sandbox/TaskSpace/futureTaskSpace.osim",
}
# States per group per model: every muscle of futureTaskSpace many times, BothLegs' 93 about once a group.
PER_GROUP = {"BothLegs": 100, "futureTaskSpace": 40}
GROUPS = ("equilibrium", "uniform", "slack", "at_width")


def prop(m, name):
    return osim.PropertyHelper.getValueDouble(m.getPropertyByName(name))


class Sampler:
    def __init__(self, path, accelerations):
        self.accelerations = accelerations
        osim.Logger.setLevelString("error")
        self.model = osim.Model(path)
        self.initial = self.model.initSystem()
        cs = self.model.getCoordinateSet()
        self.free = [
            (cs.get(i).getName(), cs.get(i).getRangeMin(), cs.get(i).getRangeMax())
            for i in range(cs.getSize())
            if not cs.get(i).getDefaultLocked()
        ]
        self.muscles = self.model.getMuscles()
        self.names = [self.muscles.get(i).getName() for i in range(self.muscles.getSize())]

    def fresh_state(self, rng, speeds):
        s = osim.State(self.initial)
        cs = self.model.getCoordinateSet()
        for name, lo, hi in self.free:
            cs.get(name).setValue(s, rng.uniform(lo, hi), False)
            cs.get(name).setSpeedValue(s, rng.uniform(-1.0, 1.0) if speeds else 0.0)
        self.model.realizeVelocity(s)
        self.state = s
        return s

    def evaluate(self, m, activation, fiber, excitation):
        s = self.state
        m.setActivation(s, activation)
        m.setStateVariableValue(s, "fiber_length", fiber)
        set_muscle_control(self.model, m, s, excitation)
        # computeActuation runs in realizeDynamics (the forces), leaving the fiber velocity; the state
        # derivatives need realizeAcceleration, which BothLegs cannot reach (its mass matrix is singular at every
        # pose, its default included: it has no forward dynamics in OpenSim).
        self.model.realizeDynamics(s)
        out = {
            "tendon_force": m.getTendonForce(s),
            "active_fiber_force": m.getActiveFiberForce(s),
            "passive_fiber_force": m.getPassiveFiberForce(s),
            "pennation_angle": m.getPennationAngle(s),
            "fiber_velocity": m.getFiberVelocity(s),
            "normalized_fiber_velocity": m.getNormalizedFiberVelocity(s),
            "tendon_length": m.getTendonLength(s),
            "active_force_length_multiplier": m.getActiveForceLengthMultiplier(s),
            "passive_force_multiplier": m.getPassiveForceMultiplier(s),
        }
        if self.accelerations:
            self.model.realizeAcceleration(s)
            out["activation_derivative"] = m.getStateVariableDerivativeValue(s, "activation")
            out["fiber_length_derivative"] = m.getStateVariableDerivativeValue(s, "fiber_length")
        return out


def properties(m):
    out = {
        "class": m.getConcreteClassName(),
        "max_isometric_force": m.getMaxIsometricForce(),
        "optimal_fiber_length": m.getOptimalFiberLength(),
        "tendon_slack_length": m.getTendonSlackLength(),
        "pennation_angle_at_optimal": m.getPennationAngleAtOptimalFiberLength(),
        "max_contraction_velocity": m.getMaxContractionVelocity(),
        "min_control": m.getMinControl(),
        "max_control": m.getMaxControl(),
    }
    for p in ("time_scale", "activation1", "activation2", "damping"):
        out[p] = prop(m, p)
    for c in ("tendon_force_length_curve", "active_force_length_curve", "passive_force_length_curve"):
        out[f"{c}_is_default"] = m.getPropertyByName(c).getValueIsDefault()
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    core = sys.argv[1]
    rng = random.Random(SEED)
    fixture = {
        "opensim_version": osim.GetVersion(),
        "generator": "scripts/reference/schutte.py",
        "models": {},
        "states": [],
    }
    for key, rel in MODELS.items():
        sampler = Sampler(f"{core}/{rel}", key != "BothLegs")
        fixture["models"][key] = {
            "source": rel,
            "muscles": {n: properties(sampler.muscles.get(n)) for n in sampler.names},
        }
        k = 0
        for group in GROUPS:
            kept = 0
            while kept < PER_GROUP[key]:
                name = sampler.names[k % len(sampler.names)]
                k += 1
                m = sampler.muscles.get(name)
                lopt = m.getOptimalFiberLength()
                lslack = m.getTendonSlackLength()
                width = lopt * math.sin(m.getPennationAngleAtOptimalFiberLength())
                if group == "at_width" and width <= 0:
                    continue
                activation = rng.uniform(0.0, 1.0)
                excitation = rng.uniform(0.0, 1.0)
                s = sampler.fresh_state(rng, group == "at_width")
                mtu = m.getLength(s)
                extra = {}
                if group == "equilibrium":
                    # On a copy: equilibrateMuscles leaves the muscles' length caches at the equilibrium, which
                    # setting the fiber_length state afterwards does not clear (the getters would be stale).
                    s_eq = osim.State(s)
                    for i in range(sampler.muscles.getSize()):
                        sampler.muscles.get(i).setActivation(s_eq, activation)
                    sampler.model.equilibrateMuscles(s_eq)
                    eq = m.getFiberLength(s_eq)
                    extra["equilibrium_fiber_length"] = eq
                    fiber = eq * (1.0 + rng.uniform(-0.02, 0.02))
                elif group == "uniform":
                    fiber = max(rng.uniform(0.5, 1.6) * lopt, 1.0001 * width)
                elif group == "slack":
                    along = (mtu - lslack) * (1.0 + rng.uniform(0.0, 0.05))
                    if along <= 0:
                        continue
                    fiber = math.sqrt(along * along + width * width)
                else:
                    fiber = width
                out = sampler.evaluate(m, activation, fiber, excitation)
                if not all(math.isfinite(v) for v in out.values()):
                    log(f"{key} {group} {name}: not finite, skipped: {out}")
                    continue
                fixture["states"].append({
                    "model": key,
                    "group": group,
                    "muscle": name,
                    "activation": activation,
                    "excitation": excitation,
                    "fiber_length": fiber,
                    "mtu_length": mtu,
                    "mtu_speed": m.getLengtheningSpeed(s),
                    **extra,
                    **out,
                })
                kept += 1
            log(f"{key} {group}: {kept} states, {k} drawn")
    write_fixture("schutte.json", fixture)


if __name__ == "__main__":
    main()
