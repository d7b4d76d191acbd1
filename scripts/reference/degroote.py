"""DeGrooteFregly2016Muscle states as OpenSim 4.6 computes them -> tests/fixtures/opensim/degroote.json.

Usage: .venv-osim/bin/python scripts/reference/degroote.py [gait2392_thelen2003muscle.osim]

The Thelen gait2392 converted by OpenSim's own DeGrooteFregly2016Muscle.replaceMuscles(model); every converted
muscle's properties are recorded (`converted`) so the TS converter is checked against them. States as thelen.py
and millard.py draw them (muscles in turn through all 92; pose seeded, leg and lumbar coordinates uniform in their
ranges, speeds zero; fresh copy of the initial state each), but the fiber state is the normalized tendon force f_T:
  equilibrium:      the muscle's computeInitialFiberEquilibrium (OpenSim's bisection on f_T, recorded) times (1 + uniform(-2%, 2%));
  uniform:          f_T of the tendon when the fiber is uniform in [0.55, 1.45] L_opt;
  slack_tendon:     f_T uniform in [0, 0.005] (the tendon at or just above L_slack; OpenSim bounds f_T >= 0) at
                    low activation;
  fast_lengthening: f_T 1.2..4 times the fiber's isometric force along the tendon at equilibrium;
  fast_shortening:  f_T 0..0.8 times it;
  implicit:         the same model in tendon_compliance_dynamics_mode 'implicit', f_T as `uniform` and the
                    discrete d f_T/dt uniform in [-5, 5] /s (the fiber velocity then comes from it).
Then setActivation, setStateVariableValue('normalized_tendon_force'), the excitation (uniform in [0, 1]) as the
muscle's control, realizeAcceleration, and the getters plus the state derivatives. States keep the MTU within
0.5..1.5 of L_opt + L_slack, the fiber within 0.5..1.8 L_opt and every output finite (far from equilibrium at low
activation the inverse force-velocity curve's sinh overflows); the rest are counted and replaced.
"""

import math
import random

import opensim as osim
from osim_common import (
    coordinate_ranges,
    default_pose,
    finite_or_none,
    load_model,
    log,
    model_path_from_argv,
    random_pose,
    set_pose,
    write_fixture,
)

SEED = 2016
PER_GROUP = 50
# DeGrooteFregly2016Muscle.h tendon curve constants: used only to pick f_T for a chosen fiber length; every
# recorded number comes from OpenSim itself.
C1, C2, C3 = 0.2, 1.0, 0.2


def converted_model(path, mode):
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    osim.DeGrooteFregly2016Muscle.replaceMuscles(model)
    if mode != "explicit":
        muscles = model.updMuscles()
        for i in range(muscles.getSize()):
            osim.DeGrooteFregly2016Muscle.safeDownCast(muscles.get(i)).set_tendon_compliance_dynamics_mode(mode)
    state = model.initSystem()
    return model, state


def properties(m):
    return {
        "class": m.getConcreteClassName(),
        "max_isometric_force": m.get_max_isometric_force(),
        "optimal_fiber_length": m.get_optimal_fiber_length(),
        "tendon_slack_length": m.get_tendon_slack_length(),
        "pennation_angle_at_optimal": m.get_pennation_angle_at_optimal(),
        "max_contraction_velocity": m.get_max_contraction_velocity(),
        "activation_time_constant": m.get_activation_time_constant(),
        "deactivation_time_constant": m.get_deactivation_time_constant(),
        "default_activation": m.get_default_activation(),
        "default_normalized_tendon_force": m.get_default_normalized_tendon_force(),
        "active_force_width_scale": m.get_active_force_width_scale(),
        "fiber_damping": m.get_fiber_damping(),
        "ignore_passive_fiber_force": m.get_ignore_passive_fiber_force(),
        "passive_fiber_strain_at_one_norm_force": m.get_passive_fiber_strain_at_one_norm_force(),
        "tendon_strain_at_one_norm_force": m.get_tendon_strain_at_one_norm_force(),
        "tendon_compliance_dynamics_mode": m.get_tendon_compliance_dynamics_mode(),
        "activation_dynamics_smoothing": m.get_activation_dynamics_smoothing(),
        "ignore_tendon_compliance": m.get_ignore_tendon_compliance(),
        "ignore_activation_dynamics": m.get_ignore_activation_dynamics(),
        "min_control": finite_or_none(m.getMinControl()),
        "max_control": finite_or_none(m.getMaxControl()),
        "applies_force": m.get_appliesForce(),
    }


class Sampler:
    def __init__(self, model, state):
        self.model = model
        self.initial = osim.State(state)
        self.state = state
        self.ranges = coordinate_ranges(model)
        self.default = default_pose(model)
        self.muscles = model.getMuscles()
        self.names = [self.muscles.get(i).getName() for i in range(self.muscles.getSize())]

    def muscle(self, name):
        return osim.DeGrooteFregly2016Muscle.safeDownCast(self.muscles.get(name))

    def fresh_state(self, pose):
        self.state = osim.State(self.initial)
        set_pose(self.model, self.state, pose)
        self.model.realizePosition(self.state)

    def equilibrium(self, name, activation):
        m = self.muscle(name)
        m.setActivation(self.state, activation)
        # This muscle's own computeInitialFiberEquilibrium (Model.equilibrateMuscles would fail on any other
        # muscle whose bisection has no sign change at this pose).
        m.computeInitialFiberEquilibrium(self.state)
        return m.getStateVariableValue(self.state, "normalized_tendon_force")

    def evaluate(self, name, activation, ft, excitation, ft_dot=None):
        m = self.muscle(name)
        s = self.state
        m.setActivation(s, activation)
        m.setStateVariableValue(s, "normalized_tendon_force", ft)
        if ft_dot is not None:
            m.setDiscreteVariableValue(s, "implicitderiv_normalized_tendon_force", ft_dot)
        self.model.realizeVelocity(s)
        controls = self.model.updControls(s)
        m.setControls(osim.Vector(1, excitation), controls)
        self.model.setControls(s, controls)
        self.model.realizeAcceleration(s)
        out = {
            "fiber_velocity": m.getFiberVelocity(s),
            "normalized_fiber_velocity": m.getNormalizedFiberVelocity(s),
            "tendon_force": m.getTendonForce(s),
            "active_fiber_force": m.getActiveFiberForce(s),
            "passive_fiber_force": m.getPassiveFiberForce(s),
            "passive_fiber_elastic_force": m.getPassiveFiberElasticForce(s),
            "pennation_angle": m.getPennationAngle(s),
            "activation_used": m.getActivation(s),
            "fiber_length": m.getFiberLength(s),
            "tendon_length": m.getTendonLength(s),
            "active_force_length_multiplier": m.getActiveForceLengthMultiplier(s),
            "passive_force_multiplier": m.getPassiveForceMultiplier(s),
            "force_velocity_multiplier": m.getForceVelocityMultiplier(s),
            "tendon_stiffness": m.getTendonStiffness(s),
            "activation_derivative": m.getStateVariableDerivativeValue(s, "activation"),
        }
        if ft_dot is not None:
            out["equilibrium_residual"] = m.getEquilibriumResidual(s)
        else:
            out["normalized_tendon_force_derivative"] = m.getStateVariableDerivativeValue(s, "normalized_tendon_force")
        return out


def tendon_force_for_length(m, tendon_length):
    kt = math.log((1.0 + C3) / C1) / (1.0 + m.get_tendon_strain_at_one_norm_force() - C2)
    return C1 * math.exp(kt * (tendon_length / m.get_tendon_slack_length() - C2)) - C3


def main():
    path = model_path_from_argv()
    model, state = converted_model(path, "explicit")
    implicit_model, implicit_state = converted_model(path, "implicit")
    samplers = {"explicit": Sampler(model, state), "implicit": Sampler(implicit_model, implicit_state)}
    rng = random.Random(SEED)
    plan = [("equilibrium", PER_GROUP), ("uniform", PER_GROUP), ("slack_tendon", PER_GROUP),
            ("fast_lengthening", PER_GROUP), ("fast_shortening", PER_GROUP), ("implicit", PER_GROUP)]
    rejected = {g: 0 for g, _ in plan}
    failures = {g: 0 for g, _ in plan}
    states, results, groups = [], [], []
    counter = [0, 0]

    def attempt(group, k):
        sampler = samplers["implicit" if group == "implicit" else "explicit"]
        # The same muscle until a state is kept (up to 20 draws), so every muscle appears.
        name = sampler.names[counter[0] % len(sampler.names)]
        counter[1] += 1
        if counter[1] >= 20:
            counter[0] += 1
            counter[1] = 0
        m = sampler.muscle(name)
        lopt = m.get_optimal_fiber_length()
        lslack = m.get_tendon_slack_length()
        width = lopt * math.sin(m.get_pennation_angle_at_optimal())
        if group == "slack_tendon":
            activation = 0.01 if k % 2 == 0 else rng.uniform(0.01, 0.1)
        elif group == "fast_shortening":
            activation = rng.uniform(0.5, 1.0)
        else:
            activation = (0.01, 1.0, rng.uniform(0.01, 1.0))[k % 3]
        excitation = rng.uniform(0.0, 1.0)
        pose = random_pose(rng, sampler.ranges, sampler.default)
        sampler.fresh_state(pose)
        mtu = m.getLength(sampler.state)
        extra = {}
        ft_dot = None
        try:
            if group == "equilibrium":
                feq = sampler.equilibrium(name, activation)
                extra["equilibrium_normalized_tendon_force"] = feq
                ft = feq * (1.0 + rng.uniform(-0.02, 0.02))
            elif group in ("uniform", "implicit"):
                lf = rng.uniform(0.55, 1.45) * lopt
                along = math.sqrt(max(lf * lf - width * width, 0.0))
                ft = tendon_force_for_length(m, mtu - along)
                if group == "implicit":
                    ft_dot = rng.uniform(-5.0, 5.0)
            elif group == "slack_tendon":
                ft = rng.uniform(0.0, 0.005)
            else:
                feq = sampler.equilibrium(name, activation)
                sampler.fresh_state(pose)
                iso = sampler.evaluate(name, activation, feq, excitation)
                ratio = rng.uniform(1.2, 4.0) if group == "fast_lengthening" else rng.uniform(0.0, 0.8)
                fiso = m.get_max_isometric_force()
                ft = ratio * (iso["active_fiber_force"] + iso["passive_fiber_elastic_force"]) / fiso
                ft *= math.cos(iso["pennation_angle"])
            sampler.fresh_state(pose)
        except RuntimeError:
            failures[group] += 1
            return None
        rest = lopt + lslack
        if not (0.0 <= ft <= 5.0) or not (0.5 * rest <= mtu <= 1.5 * rest):
            rejected[group] += 1
            return None
        try:
            result = sampler.evaluate(name, activation, ft, excitation, ft_dot)
        except RuntimeError:
            failures[group] += 1
            return None
        finite = all(math.isfinite(v) for v in result.values())
        if not finite or not (0.5 * lopt <= result["fiber_length"] <= 1.8 * lopt) or result["tendon_length"] >= mtu:
            rejected[group] += 1
            return None
        st = {"muscle": name, "activation": activation, "normalized_tendon_force": ft, "mtu_length": mtu,
              "excitation": excitation, **extra}
        if ft_dot is not None:
            st["normalized_tendon_force_derivative"] = ft_dot
        return st, result

    for group, count in plan:
        kept, k = 0, 0
        while kept < count:
            out = attempt(group, k)
            k += 1
            if out is None:
                continue
            states.append(out[0])
            results.append(out[1])
            groups.append(group)
            kept += 1
            counter[0] += 1
            counter[1] = 0
        log(f"{group}: {kept} kept, {rejected[group]} rejected, {failures[group]} OpenSim errors")
    explicit = samplers["explicit"]
    summary = {
        "states": len(states),
        "rejected": rejected,
        "opensim_errors": failures,
        "normalized_fiber_velocity_range": [min(r["normalized_fiber_velocity"] for r in results),
                                            max(r["normalized_fiber_velocity"] for r in results)],
    }
    log(f"summary: {summary}")
    write_fixture(
        "degroote.json",
        {
            "opensim_version": osim.GetVersion(),
            "model": "gait2392_thelen2003muscle.osim through DeGrooteFregly2016Muscle.replaceMuscles",
            "generator": "scripts/reference/degroote.py",
            "seed": SEED,
            "summary": summary,
            "converted": {n: properties(explicit.muscle(n)) for n in explicit.names},
            "groups": groups,
            "states": states,
            "results": results,
        },
    )


if __name__ == "__main__":
    main()
