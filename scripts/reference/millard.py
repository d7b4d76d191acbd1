"""Millard2012EquilibriumMuscle states as OpenSim 4.6 computes them -> tests/fixtures/opensim/millard.json.

Usage: .venv-osim/bin/python scripts/reference/millard.py [gait2392_millard2012muscle.osim]

Like thelen.py: each state is a muscle (cycling through all 92), an activation, a pose (seeded, leg and lumbar
coordinates uniform in their ranges, pelvis at default, speeds zero) and a fiber length, from a fresh copy of the
initial state: setActivation, setFiberLength, realizeDynamics, then the muscle's getters. Groups:
  equilibrium:       Model.equilibrateMuscles at that activation and pose (recorded), times (1 + uniform(-2%, 2%));
  uniform:           fiber length uniform in [0.55, 1.45] L_opt;
  slack_tendon:      tendon 0.1%..5% below L_slack, low activation;
  fast_lengthening:  tendon stretched to carry 1.2..4 times the fiber's isometric force (a f_L + f_PE along the
                     tendon at the equilibrium length);
  fast_shortening:   tendon carrying 0..0.8 of that force.
States keep the MTU within 0.5..1.5 of L_opt + L_slack and the fiber at least 0.5 L_opt (as thelen.py); the rest
are counted and replaced. Also: each muscle's properties as OpenSim uses them after finalizeFromProperties, and the
curves of the first muscle (and the inverse force-velocity curve the muscle builds) sampled with value and slope.
"""

import random

import opensim as osim
from osim_common import (
    bisect_increasing,
    coordinate_ranges,
    default_pose,
    fiber_for_along_tendon,
    load_model,
    log,
    model_path_from_argv,
    random_pose,
    set_pose,
    write_fixture,
    REPO_ROOT,
)
import math
import os

SEED = 2012
PER_GROUP = 60
DEFAULT_MODEL = os.path.abspath(os.path.join(REPO_ROOT, "..", "shared", "opensim", "gait2392_millard2012muscle.osim"))


def pick_activation(rng, k):
    return (0.01, 1.0, rng.uniform(0.01, 1.0))[k % 3]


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
        return osim.Millard2012EquilibriumMuscle.safeDownCast(self.muscles.get(name))

    def fresh_state(self, pose):
        self.state = osim.State(self.initial)
        set_pose(self.model, self.state, pose)
        self.model.realizePosition(self.state)

    def equilibrium_fiber(self, name, activation):
        m = self.muscles.get(name)
        m.setActivation(self.state, activation)
        self.model.equilibrateMuscles(self.state)
        return m.getFiberLength(self.state)

    def evaluate(self, name, activation, fiber_length):
        m = self.muscle(name)
        m.setActivation(self.state, activation)
        m.setFiberLength(self.state, fiber_length)
        self.model.realizeDynamics(self.state)
        s = self.state
        return {
            "fiber_velocity": m.getFiberVelocity(s),
            "normalized_fiber_velocity": m.getNormalizedFiberVelocity(s),
            "tendon_force": m.getTendonForce(s),
            "active_fiber_force": m.getActiveFiberForce(s),
            "passive_fiber_force": m.getPassiveFiberForce(s),
            "passive_fiber_elastic_force": m.getPassiveFiberElasticForce(s),
            "passive_fiber_damping_force": m.getPassiveFiberDampingForce(s),
            "pennation_angle": m.getPennationAngle(s),
            "activation_used": m.getActivation(s),
            "fiber_length_used": m.getFiberLength(s),
            "tendon_length": m.getTendonLength(s),
            "active_force_length_multiplier": m.getActiveForceLengthMultiplier(s),
            "passive_force_multiplier": m.getPassiveForceMultiplier(s),
            "force_velocity_multiplier": m.getForceVelocityMultiplier(s),
            "tendon_stiffness": m.getTendonStiffness(s),
        }


def muscle_parameters(m):
    """The muscle's properties as the file and OpenSim's defaults set them (the input of the TS model)."""
    fal = m.getActiveForceLengthCurve()
    fv = m.getForceVelocityCurve()
    fpe = m.getFiberForceLengthCurve()
    fse = m.getTendonForceLengthCurve()
    return {
        "max_isometric_force": m.getMaxIsometricForce(),
        "optimal_fiber_length": m.getOptimalFiberLength(),
        "tendon_slack_length": m.getTendonSlackLength(),
        "pennation_angle_at_optimal": m.getPennationAngleAtOptimalFiberLength(),
        "max_contraction_velocity": m.getMaxContractionVelocity(),
        "activation_time_constant": m.get_activation_time_constant(),
        "deactivation_time_constant": m.get_deactivation_time_constant(),
        "minimum_activation": m.get_minimum_activation(),
        "maximum_pennation_angle": m.get_maximum_pennation_angle(),
        "fiber_damping": m.get_fiber_damping(),
        "default_activation": m.get_default_activation(),
        "ignore_tendon_compliance": m.get_ignore_tendon_compliance(),
        "ignore_activation_dynamics": m.get_ignore_activation_dynamics(),
        "active_force_length_curve": {
            "min_norm_active_fiber_length": fal.get_min_norm_active_fiber_length(),
            "transition_norm_fiber_length": fal.get_transition_norm_fiber_length(),
            "max_norm_active_fiber_length": fal.get_max_norm_active_fiber_length(),
            "shallow_ascending_slope": fal.get_shallow_ascending_slope(),
            "minimum_value": fal.get_minimum_value(),
        },
        "force_velocity_curve": {
            "concentric_slope_at_vmax": fv.get_concentric_slope_at_vmax(),
            "concentric_slope_near_vmax": fv.get_concentric_slope_near_vmax(),
            "isometric_slope": fv.get_isometric_slope(),
            "eccentric_slope_at_vmax": fv.get_eccentric_slope_at_vmax(),
            "eccentric_slope_near_vmax": fv.get_eccentric_slope_near_vmax(),
            "max_eccentric_velocity_force_multiplier": fv.get_max_eccentric_velocity_force_multiplier(),
            "concentric_curviness": fv.get_concentric_curviness(),
            "eccentric_curviness": fv.get_eccentric_curviness(),
        },
        "fiber_force_length_curve": {
            "strain_at_zero_force": fpe.get_strain_at_zero_force(),
            "strain_at_one_norm_force": fpe.get_strain_at_one_norm_force(),
        },
        "tendon_force_length_curve": {"strain_at_one_norm_force": fse.get_strain_at_one_norm_force()},
    }


def muscle_properties(m):
    fal = m.getActiveForceLengthCurve()
    fv = m.getForceVelocityCurve()
    fpe = m.getFiberForceLengthCurve()
    fse = m.getTendonForceLengthCurve()
    return {
        "fiber_damping": m.getFiberDamping(),
        "minimum_activation": m.getMinimumActivation(),
        "minimum_fiber_length": m.getMinimumFiberLength(),
        "minimum_fiber_length_along_tendon": m.getMinimumFiberLengthAlongTendon(),
        "fal_minimum_value": fal.getMinValue(),
        "fv_concentric_slope_at_vmax": fv.getConcentricSlopeAtVmax(),
        "fv_eccentric_slope_at_vmax": fv.getEccentricSlopeAtVmax(),
        "fpe_stiffness_at_low_force_in_use": fpe.getStiffnessAtLowForceInUse(),
        "fpe_stiffness_at_one_norm_force_in_use": fpe.getStiffnessAtOneNormForceInUse(),
        "fpe_curviness_in_use": fpe.getCurvinessInUse(),
        "fse_stiffness_at_one_norm_force_in_use": fse.getStiffnessAtOneNormForceInUse(),
        "fse_norm_force_at_toe_end_in_use": fse.getNormForceAtToeEndInUse(),
        "fse_curviness_in_use": fse.getCurvinessInUse(),
    }


def sample_curve(curve, lo, hi, n):
    xs = [lo + (hi - lo) * i / (n - 1) for i in range(n)]
    return {"x": xs, "value": [curve.calcValue(x) for x in xs], "slope": [curve.calcDerivative(x, 1) for x in xs]}


def curve_samples(m):
    fv = m.getForceVelocityCurve()
    # The inverse curve as Millard2012EquilibriumMuscle::extendFinalizeFromProperties builds it.
    inv = osim.ForceVelocityInverseCurve(
        fv.getConcentricSlopeNearVmax() * 0.5,
        fv.getConcentricSlopeNearVmax(),
        fv.getIsometricSlope(),
        fv.getEccentricSlopeNearVmax() * 0.5,
        fv.getEccentricSlopeNearVmax(),
        fv.getMaxEccentricVelocityForceMultiplier(),
        fv.getConcentricCurviness(),
        fv.getEccentricCurviness(),
    )
    return {
        "muscle": m.getName(),
        "active_force_length": sample_curve(m.getActiveForceLengthCurve(), 0.3, 2.0, 61),
        "force_velocity": sample_curve(fv, -1.2, 1.2, 61),
        "force_velocity_inverse": sample_curve(inv, -0.1, 1.5, 61),
        "fiber_force_length": sample_curve(m.getFiberForceLengthCurve(), 0.9, 1.9, 61),
        "tendon_force_length": sample_curve(m.getTendonForceLengthCurve(), 0.98, 1.06, 61),
    }


def main():
    path = os.path.abspath(model_path_from_argv()) if len(os.sys.argv) > 1 else DEFAULT_MODEL
    model, state = load_model(path)
    sampler = Sampler(model, state)
    rng = random.Random(SEED)
    plan = [("equilibrium", PER_GROUP), ("uniform", PER_GROUP), ("slack_tendon", PER_GROUP),
            ("fast_lengthening", PER_GROUP), ("fast_shortening", PER_GROUP)]
    rejected = {g: 0 for g, _ in plan}
    failures = {g: 0 for g, _ in plan}
    states, results, groups = [], [], []
    counter = [0]

    def attempt(group, k):
        name = sampler.names[counter[0] % len(sampler.names)]
        counter[0] += 1
        m = sampler.muscle(name)
        lopt = m.getOptimalFiberLength()
        lslack = m.getTendonSlackLength()
        fiso = m.getMaxIsometricForce()
        height = lopt * math.sin(m.getPennationAngleAtOptimalFiberLength())
        if group == "slack_tendon":
            activation = 0.01 if k % 2 == 0 else rng.uniform(0.01, 0.1)
        elif group == "fast_shortening":
            activation = rng.uniform(0.5, 1.0)
        else:
            activation = pick_activation(rng, k)
        pose = random_pose(rng, sampler.ranges, sampler.default)
        sampler.fresh_state(pose)
        mtu = m.getLength(sampler.state)
        extra = {}
        try:
            if group == "equilibrium":
                leq = sampler.equilibrium_fiber(name, activation)
                extra["equilibrium_fiber_length"] = leq
                lf = leq * (1.0 + rng.uniform(-0.02, 0.02))
            elif group == "uniform":
                lf = rng.uniform(0.55, 1.45) * lopt
            elif group == "slack_tendon":
                lf = fiber_for_along_tendon(mtu - lslack * (1.0 - rng.uniform(0.001, 0.05)), height)
            else:
                leq = sampler.equilibrium_fiber(name, activation)
                sampler.fresh_state(pose)
                iso = sampler.evaluate(name, activation, leq)
                ratio = rng.uniform(1.2, 4.0) if group == "fast_lengthening" else rng.uniform(0.0, 0.8)
                target = ratio * (iso["active_fiber_force"] + iso["passive_fiber_elastic_force"]) / fiso
                target *= math.cos(iso["pennation_angle"])
                fse = m.getTendonForceLengthCurve()
                tln = bisect_increasing(fse.calcValue, target, 1.0, 1.5)
                lf = fiber_for_along_tendon(mtu - lslack * tln, height)
            sampler.fresh_state(pose)
        except RuntimeError:
            failures[group] += 1
            return None
        rest = lopt + lslack
        if lf is None or not (0.5 * rest <= mtu <= 1.5 * rest) or lf < 0.5 * lopt:
            rejected[group] += 1
            return None
        try:
            result = sampler.evaluate(name, activation, lf)
        except RuntimeError:
            failures[group] += 1
            return None
        st = {"muscle": name, "activation": activation, "fiber_length": lf, "mtu_length": mtu, **extra}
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
        log(f"{group}: {kept} kept, {rejected[group]} rejected, {failures[group]} OpenSim errors")
    summary = {
        "states": len(states),
        "rejected": rejected,
        "opensim_errors": failures,
        "clamped": sum(r["fiber_length_used"] != s["fiber_length"] for s, r in zip(states, results)),
        "tendon_slack": sum(r["tendon_length"] < sampler.muscle(s["muscle"]).getTendonSlackLength()
                            for s, r in zip(states, results)),
        "normalized_fiber_velocity_range": [min(r["normalized_fiber_velocity"] for r in results),
                                            max(r["normalized_fiber_velocity"] for r in results)],
    }
    log(f"summary: {summary}")
    write_fixture(
        "millard.json",
        {
            "opensim_version": osim.GetVersion(),
            "model": os.path.basename(path),
            "generator": "scripts/reference/millard.py",
            "seed": SEED,
            "summary": summary,
            "muscle_parameters": {n: muscle_parameters(sampler.muscle(n)) for n in sampler.names},
            "muscle_properties": {n: muscle_properties(sampler.muscle(n)) for n in sampler.names},
            "curves": curve_samples(sampler.muscle(sampler.names[0])),
            "groups": groups,
            "states": states,
            "results": results,
        },
    )


if __name__ == "__main__":
    main()
