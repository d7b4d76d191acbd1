"""Thelen2003Muscle states as OpenSim 4.6 computes them -> tests/fixtures/opensim/thelen.json.

Usage: .venv-osim/bin/python scripts/reference/thelen.py [model.osim]

Each state is a muscle (cycling through all 92), an activation, a pose (seeded, uniform in the coordinate ranges
of the leg and lumbar coordinates; pelvis at default; speeds zero) and a fiber length. Three equal groups:
  equilibrium: OpenSim's static equilibrium fiber length (Model.equilibrateMuscles at that activation and pose)
               times (1 + uniform(-2%, +2%));
  uniform:     fiber length uniform in [0.55, 1.45] L_opt;
  robustness:  alternately a slack tendon at low activation (tendon length 0.1%..5% below L_slack, which needs a
               long fiber for the MTU length) and fast lengthening (tendon force 1.2..4 times the fiber's
               isometric force a f_L + f_PE, reaching into the eccentric extrapolation region).
States are kept only where the MTU length is within 0.5..1.5 of (L_opt + L_slack) and the fiber length is at least
0.5 L_opt (the 2014 report's section 4.1 rules); the rest are counted as rejected and replaced.
For each state: coordinates set, muscle.setActivation, muscle.setFiberLength, model.realizeDynamics, then the
muscle's getters are read.
"""

import math
import random

import opensim as osim
from osim_common import (
    LUMBAR_COORDINATES,
    SIDES,
    coordinate_ranges,
    default_pose,
    leg_coordinate_names,
    load_model,
    log,
    model_path_from_argv,
    set_pose,
    write_fixture,
)

SEED = 2003
PER_GROUP = 110
# Thelen 2003 tendon curve constants as OpenSim 4.6 Thelen2003Muscle.cpp writes them (calcfse): used only to pick
# the tendon strain that gives a target force; every recorded number comes from OpenSim itself.
K_TOE = 3.0
F_TOE = 0.33


def tendon_strain_for_force(fse, e0):
    """Inverse of Thelen2003Muscle::calcfse (exponential toe, then linear) for a normalised tendon force."""
    t1 = math.exp(3.0)
    e_toe = 99.0 * e0 * t1 / (166.0 * t1 - 67.0)
    k_lin = 0.67 / (e0 - e_toe)
    if fse > F_TOE:
        return e_toe + (fse - F_TOE) / k_lin
    return e_toe / K_TOE * math.log(1.0 + fse * (math.exp(K_TOE) - 1.0) / F_TOE)


def pick_activation(rng, k):
    """0.01, 1.0 and uniform in [0.01, 1], in turn."""
    return (0.01, 1.0, rng.uniform(0.01, 1.0))[k % 3]


def random_pose(rng, ranges, default):
    pose = dict(default)
    for c in [c for s in SIDES for c in leg_coordinate_names(s)] + list(LUMBAR_COORDINATES):
        pose[c] = rng.uniform(*ranges[c])
    return pose


def fiber_for_tendon_length(thelen, mtu, tendon_length):
    """Fiber length whose projection along the tendon fills the MTU (fixed-width pennation, as in OpenSim)."""
    along = mtu - tendon_length
    if along <= 0:
        return None
    height = thelen.getOptimalFiberLength() * math.sin(thelen.getPennationAngleAtOptimalFiberLength())
    return math.sqrt(along * along + height * height)


class Sampler:
    def __init__(self, model, state):
        self.model = model
        self.state = state
        self.initial = osim.State(state)
        self.ranges = coordinate_ranges(model)
        self.default = default_pose(model)
        self.muscles = model.getMuscles()
        self.names = [self.muscles.get(i).getName() for i in range(self.muscles.getSize())]
        self.counter = 0

    def thelen(self, name):
        return osim.Thelen2003Muscle.safeDownCast(self.muscles.get(name))

    def fresh_state(self, pose):
        """Start every state from the initial one, so no earlier sample's fiber states linger."""
        self.state = osim.State(self.initial)
        set_pose(self.model, self.state, pose)
        self.model.realizePosition(self.state)

    def mtu(self, name):
        return self.muscles.get(name).getLength(self.state)

    def equilibrium_fiber(self, name, activation):
        m = self.muscles.get(name)
        m.setActivation(self.state, activation)
        self.model.equilibrateMuscles(self.state)
        return m.getFiberLength(self.state)

    def evaluate(self, name, activation, fiber_length):
        m = self.thelen(name)
        m.setActivation(self.state, activation)
        m.setFiberLength(self.state, fiber_length)
        self.model.realizeDynamics(self.state)
        s = self.state
        return {
            "fiber_velocity": m.getFiberVelocity(s),
            "tendon_force": m.getTendonForce(s),
            "active_fiber_force": m.getActiveFiberForce(s),
            "passive_fiber_force": m.getPassiveFiberForce(s),
            "pennation_angle": m.getPennationAngle(s),
            "activation_used": m.getActivation(s),
            "tendon_length": m.getTendonLength(s),
            # Extras for debugging (all OpenSim getters):
            "fiber_length_used": m.getFiberLength(s),
            "mtu_length_used": m.getLength(s),
            "normalized_fiber_velocity": m.getNormalizedFiberVelocity(s),
            "fiber_force": m.getFiberForce(s),
            "active_force_length_multiplier": m.getActiveForceLengthMultiplier(s),
            "passive_force_multiplier": m.getPassiveForceMultiplier(s),
            "force_velocity_multiplier": m.getForceVelocityMultiplier(s),
        }


def classify(sampler, state, result):
    """Which branch of Thelen2003Muscle::calcdlceN the state exercises, from OpenSim's own outputs."""
    m = sampler.thelen(state["muscle"])
    fiso = m.getMaxIsometricForce()
    a = result["activation_used"]
    fal = result["active_force_length_multiplier"]
    # F_CE = a f_L f_V = f_SE / cos(phi) - f_PE, normalised by F_max (Thelen2003Muscle.cpp calcFiberVelocityInfo).
    fce = result["tendon_force"] / fiso / math.cos(result["pennation_angle"]) - result["passive_fiber_force"] / fiso
    eccentric_limit = a * fal * m.get_Flen() * m.get_fv_linear_extrap_threshold()
    # calcdlceN uses Thelen's curve only for 0 < F_CE < limit; F_CE <= 0 or >= limit take the linear extrapolation.
    return {
        "tendon_slack": result["tendon_length"] < m.getTendonSlackLength(),
        "fce_negative": fce < 0,
        "concentric_extrapolated": fce <= 0,
        "eccentric_extrapolated": fce >= eccentric_limit,
    }


def main():
    model_path = model_path_from_argv()
    model, state = load_model(model_path)
    sampler = Sampler(model, state)
    rng = random.Random(SEED)
    states, results, groups = [], [], []
    rejected = {"equilibrium": 0, "uniform": 0, "slack_tendon": 0, "fast_lengthening": 0}
    failures = {k: 0 for k in rejected}

    def attempt(group, k):
        name = sampler.names[sampler.counter % len(sampler.names)]
        sampler.counter += 1
        m = sampler.thelen(name)
        lopt = m.getOptimalFiberLength()
        lslack = m.getTendonSlackLength()
        if group == "slack_tendon":
            activation = 0.01 if k % 2 == 0 else rng.uniform(0.01, 0.1)
        else:
            activation = pick_activation(rng, k)
        pose = random_pose(rng, sampler.ranges, sampler.default)
        sampler.fresh_state(pose)
        mtu = sampler.mtu(name)
        if group == "equilibrium":
            try:
                lf = sampler.equilibrium_fiber(name, activation) * (1.0 + rng.uniform(-0.02, 0.02))
            except RuntimeError:
                failures[group] += 1
                return None
            sampler.fresh_state(pose)
        elif group == "uniform":
            lf = rng.uniform(0.55, 1.45) * lopt
        elif group == "slack_tendon":
            lf = fiber_for_tendon_length(m, mtu, lslack * (1.0 - rng.uniform(0.001, 0.05)))
        else:
            # Fiber isometric force at the equilibrium length, then a tendon stretched to ratio times that.
            try:
                leq = sampler.equilibrium_fiber(name, activation)
            except RuntimeError:
                failures[group] += 1
                return None
            sampler.fresh_state(pose)
            iso = sampler.evaluate(name, activation, leq)
            fiso = m.getMaxIsometricForce()
            target = rng.uniform(1.2, 4.0) * (iso["active_fiber_force"] + iso["passive_fiber_force"]) / fiso
            strain = tendon_strain_for_force(target * math.cos(iso["pennation_angle"]), m.get_FmaxTendonStrain())
            lf = fiber_for_tendon_length(m, mtu, lslack * (1.0 + strain))
            sampler.fresh_state(pose)
        rest = lopt + lslack
        if lf is None or not (0.5 * rest <= mtu <= 1.5 * rest) or lf < 0.5 * lopt:
            rejected[group] += 1
            return None
        try:
            result = sampler.evaluate(name, activation, lf)
        except RuntimeError:
            failures[group] += 1
            return None
        st = {"muscle": name, "activation": activation, "fiber_length": lf, "mtu_length": mtu, "pose": pose}
        return st, result

    plan = [("equilibrium", PER_GROUP), ("uniform", PER_GROUP), ("slack_tendon", PER_GROUP // 2),
            ("fast_lengthening", PER_GROUP - PER_GROUP // 2)]
    for group, count in plan:
        kept = 0
        k = 0
        while kept < count:
            out = attempt(group, k)
            k += 1
            if out is None:
                continue
            states.append(out[0])
            results.append(out[1])
            groups.append(group)
            kept += 1
        log(f"{group}: {kept} kept, {rejected[group]} rejected by the 4.1 rules, {failures[group]} OpenSim errors")

    regions = [classify(sampler, s, r) for s, r in zip(states, results)]
    summary = {
        "states": len(states),
        "per_group": {g: groups.count(g) for g, _ in plan},
        "rejected_by_section_4_1_rules": rejected,
        "opensim_errors": failures,
        "tendon_slack": sum(r["tendon_slack"] for r in regions),
        "fce_negative": sum(r["fce_negative"] for r in regions),
        "concentric_extrapolated": sum(r["concentric_extrapolated"] for r in regions),
        "eccentric_extrapolated": sum(r["eccentric_extrapolated"] for r in regions),
        "normalized_fiber_velocity_min": min(r["normalized_fiber_velocity"] for r in results),
        "normalized_fiber_velocity_max": max(r["normalized_fiber_velocity"] for r in results),
        "activation_clamped": sum(abs(r["activation_used"] - s["activation"]) > 0 for s, r in zip(states, results)),
        "fiber_length_changed": sum(r["fiber_length_used"] != s["fiber_length"] for s, r in zip(states, results)),
    }
    summary["thelen_curve"] = sum(
        not (r["concentric_extrapolated"] or r["eccentric_extrapolated"]) for r in regions
    )
    for g, _ in plan:
        vs = [r["normalized_fiber_velocity"] for r, gg in zip(results, groups) if gg == g]
        rs = [r for r, gg in zip(regions, groups) if gg == g]
        summary[f"group_{g}"] = {
            "normalized_fiber_velocity_range": [min(vs), max(vs)],
            **{key: sum(r[key] for r in rs) for key in rs[0]},
            "thelen_curve": sum(not (r["concentric_extrapolated"] or r["eccentric_extrapolated"]) for r in rs),
        }
    log(f"summary: {summary}")
    params = {}
    for name in sampler.names:
        m = sampler.thelen(name)
        params[name] = {
            "max_isometric_force": m.getMaxIsometricForce(),
            "optimal_fiber_length": m.getOptimalFiberLength(),
            "tendon_slack_length": m.getTendonSlackLength(),
            "pennation_angle_at_optimal": m.getPennationAngleAtOptimalFiberLength(),
            "max_contraction_velocity": m.getMaxContractionVelocity(),
        }
    write_fixture(
        "thelen.json",
        {
            "opensim_version": osim.GetVersion(),
            "model": "gait2392_thelen2003muscle.osim",
            "generator": "scripts/reference/thelen.py",
            "seed": SEED,
            "summary": summary,
            "muscle_parameters": params,
            "groups": groups,
            "regions": regions,
            "states": states,
            "results": results,
        },
    )


if __name__ == "__main__":
    main()
