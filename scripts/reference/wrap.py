"""Muscle wrapping as OpenSim 4.6 computes it -> tests/fixtures/opensim/wrap.json.

Usage: .venv-osim/bin/python scripts/reference/wrap.py arm26.osim model_Rajagopal2015_posed.osim \
    ThoracoscapularShoulderModel.osim

Two parts:
- `cases`: small models built here, one body on a PinJoint or SliderJoint to ground, a PathSpring whose 2-4
  point path wraps over a WrapCylinder, WrapSphere, WrapEllipsoid or WrapTorus (on ground or on the moving
  body; several quadrants, the ellipsoid's three methods, ranges, two wraps on one path), the coordinate swept
  over its range.
- `arm26`: the six muscles of arm26.osim (TRIlong over three wraps, TRIlat, TRImed, BIClong, BRA over one,
  BICshort over none) at seeded random shoulder and elbow angles.
- `rajagopal`: the right leg's wrapped muscles of Rajagopal et al. (2016)'s model (opensim-core 4.6
  Applications/opensense/test/model_Rajagopal2015_posed.osim) at seeded random hip, knee and ankle angles.
- `shoulder`: the thoracoscapular shoulder model's wrapped muscles (opensim-core 4.6
  OpenSim/Tests/shared/ThoracoscapularShoulderModel.osim) near its default pose, its PointConstraint off.
Each sample holds every body's pose in ground and its twist per unit speed of each coordinate (angular velocity,
velocity of the body origin: the Jacobian of any station on it), and per path: OpenSim's length
(GeometryPath.getLength), computeMomentArm about each coordinate, the central difference of getLength
(-dL/dq, step FD_STEP), getLengtheningSpeed at unit speed of each coordinate (the others 0) and the tangent points of the current path (PathWrapPoints, in ground). The models'
wrap objects and path points are written in the project's own wrap types, so the tests need no .osim.
Headless (no visualizer), as the API runs by default: a path with one wrap then keeps the cylinder's first
tangent estimate (WrapCylinder.cpp _make_spiral_path).
"""

import math
import os
import random

import opensim as osim
from osim_common import REPO_ROOT, log, write_fixture

SEED = 26
N_ARM26 = 40
N_SWEEP = 21
# Central-difference step (rad or m) of OpenSim's own length.
FD_STEP = 1e-6
DEFAULT_ARM26 = os.path.abspath(os.path.join(REPO_ROOT, "..", "shared", "opensim", "arm26.osim"))
ARM26_MUSCLES = ("TRIlong", "TRIlat", "TRImed", "BIClong", "BICshort", "BRA")


def vec(v):
    return [v.get(0), v.get(1), v.get(2)]


def wrap_object_record(wo, body):
    """A WrapObject in the project's WrapObject type (src/model/path/wrap/types.ts)."""
    rec = {
        "name": wo.getName(),
        "body": body,
        "active": bool(wo.get_active()),
        "translation": vec(wo.get_translation()),
        "xyzBodyRotation": vec(wo.get_xyz_body_rotation()),
        "quadrant": wo.get_quadrant(),
    }
    kind = wo.getConcreteClassName()
    if kind == "WrapCylinder":
        c = osim.WrapCylinder.safeDownCast(wo)
        rec.update(kind="cylinder", radius=c.get_radius(), length=c.get_length())
    elif kind == "WrapSphere":
        rec.update(kind="sphere", radius=osim.WrapSphere.safeDownCast(wo).get_radius())
    elif kind == "WrapEllipsoid":
        rec.update(kind="ellipsoid", dimensions=vec(osim.WrapEllipsoid.safeDownCast(wo).get_dimensions()))
    elif kind == "WrapTorus":
        t = osim.WrapTorus.safeDownCast(wo)
        rec.update(kind="torus", innerRadius=t.get_inner_radius(), outerRadius=t.get_outer_radius())
    else:
        raise ValueError(kind)
    return rec


def all_wrap_objects(model):
    out = []
    frames = [model.getGround()] + [model.getBodySet().get(i) for i in range(model.getBodySet().getSize())]
    for f in frames:
        ws = f.getWrapObjectSet()
        for i in range(ws.getSize()):
            out.append(wrap_object_record(ws.get(i), f.getName()))
    return out


def path_record(path, state):
    pps = path.getPathPointSet()
    points = []
    for i in range(pps.getSize()):
        p = pps.get(i)
        if p.getConcreteClassName() not in ("PathPoint", "ConditionalPathPoint"):
            raise ValueError(f"{p.getName()}: {p.getConcreteClassName()} not recorded by this script")
        # a ConditionalPathPoint's activity is recorded per sample ("active")
        points.append({"name": p.getName(), "body": p.getParentFrame().getName(), "location": vec(p.getLocation(state))})
    wraps = []
    ws = path.getWrapSet()
    for i in range(ws.getSize()):
        w = ws.get(i)
        wraps.append({"wrapObject": w.get_wrap_object(), "method": w.get_method(), "range": [w.get_range(0), w.get_range(1)]})
    return {"points": points, "wraps": wraps}


def body_names(model):
    return ["ground"] + [model.getBodySet().get(i).getName() for i in range(model.getBodySet().getSize())]


def frame_of(model, name):
    return model.getGround() if name == "ground" else model.getBodySet().get(name)


def sample(model, state, paths, coords, pose, only_bodies=None):
    """One pose: body poses and twists (of `only_bodies` if given), and per path length, moment arms, dL/dq,
    lengthening speeds and tangent points."""
    cs = model.getCoordinateSet()
    for name, value in pose.items():
        cs.get(name).setValue(state, value, False)
    for i in range(cs.getSize()):
        cs.get(i).setSpeedValue(state, 0.0)
    model.realizeVelocity(state)
    bodies = {}
    speeds = {}
    names = [b for b in body_names(model) if only_bodies is None or b in only_bodies]
    for b in names:
        x = frame_of(model, b).getTransformInGround(state)
        r = x.R().asMat33()
        bodies[b] = {"rotation": [r.get(i, j) for i in range(3) for j in range(3)], "origin": vec(x.p()), "twist": {}}
    for c in coords:
        for i in range(cs.getSize()):
            cs.get(i).setSpeedValue(state, 1.0 if cs.get(i).getName() == c else 0.0)
        model.realizeVelocity(state)
        for b in names:
            v = frame_of(model, b).getVelocityInGround(state)
            bodies[b]["twist"][c] = vec(v.get(0)) + vec(v.get(1))
        for n, p in paths.items():
            speeds.setdefault(n, {})[c] = p.getLengtheningSpeed(state)
    for i in range(cs.getSize()):
        cs.get(i).setSpeedValue(state, 0.0)
    model.realizePosition(state)
    out = {"pose": dict(pose), "bodies": bodies, "paths": {}}
    for name, path in paths.items():
        model.realizePosition(state)
        pps = path.getPathPointSet()
        rec = {"length": path.getLength(state), "active": [bool(pps.get(k).isActive(state)) for k in range(pps.getSize())]}
        cur = path.getCurrentPath(state)
        tangents = []
        for k in range(cur.getSize()):
            p = cur.get(k)
            if p.getConcreteClassName() == "PathWrapPoint":
                tangents.append([p.getName()] + vec(p.getLocationInGround(state)))
        rec["tangentPoints"] = tangents
        rec["momentArm"] = {c: path.computeMomentArm(state, cs.get(c)) for c in coords}
        rec["dLdq"] = {}
        rec["speed"] = speeds[name]
        out["paths"][name] = rec
    for c in coords:
        q = pose[c]
        lengths = []
        for qq in (q + FD_STEP, q - FD_STEP):
            cs.get(c).setValue(state, qq, False)
            model.realizePosition(state)
            lengths.append({n: p.getLength(state) for n, p in paths.items()})
        cs.get(c).setValue(state, q, False)
        model.realizePosition(state)
        for n in paths:
            out["paths"][n]["dLdq"][c] = (lengths[0][n] - lengths[1][n]) / (2 * FD_STEP)
    return out


# ---- synthetic cases ----


def make_wrap(spec):
    kind = spec["kind"]
    if kind == "cylinder":
        wo = osim.WrapCylinder()
        wo.set_radius(spec["radius"])
        wo.set_length(spec["length"])
    elif kind == "sphere":
        wo = osim.WrapSphere()
        wo.set_radius(spec["radius"])
    elif kind == "ellipsoid":
        wo = osim.WrapEllipsoid()
        wo.set_dimensions(osim.Vec3(*spec["dimensions"]))
    else:
        wo = osim.WrapTorus()
        wo.set_inner_radius(spec["innerRadius"])
        wo.set_outer_radius(spec["outerRadius"])
    wo.setName(spec["name"])
    wo.set_translation(osim.Vec3(*spec.get("translation", (0, 0, 0))))
    wo.set_xyz_body_rotation(osim.Vec3(*spec.get("rotation", (0, 0, 0))))
    wo.set_quadrant(spec.get("quadrant", "all"))
    wo.set_active(spec.get("active", True))
    return wo


def build_case(case):
    model = osim.Model()
    model.setName("case")
    ground = model.getGround()
    arm = osim.Body("arm", 1.0, osim.Vec3(0), osim.Inertia(0.01, 0.01, 0.01))
    model.addBody(arm)
    orient = osim.Vec3(*case.get("jointOrientation", (0, 0, 0)))
    origin = osim.Vec3(*case.get("jointOrigin", (0, 0, 0)))
    if case["joint"] == "pin":
        joint = osim.PinJoint("joint", ground, origin, orient, arm, osim.Vec3(0), osim.Vec3(0))
    else:
        joint = osim.SliderJoint("joint", ground, origin, orient, arm, osim.Vec3(0), osim.Vec3(0))
    coord = joint.updCoordinate()
    coord.setName("q")
    lo, hi = case["range"]
    coord.setRangeMin(lo)
    coord.setRangeMax(hi)
    model.addJoint(joint)
    frames = {"ground": ground, "arm": arm}
    objects = {}
    for spec in case["wrapObjects"]:
        wo = make_wrap(spec)
        frames[spec["body"]].addWrapObject(wo)
        objects[spec["name"]] = wo
    spring = osim.PathSpring("path", 0.1, 1.0, 0.0)
    gp = spring.updGeometryPath()
    for i, point in enumerate(case["points"]):
        body, loc = point[0], point[1]
        if len(point) == 2:
            gp.appendNewPathPoint(f"p{i + 1}", frames[body], osim.Vec3(*loc))
        else:
            # a ConditionalPathPoint, in the path while q lies in the range given
            cp = osim.ConditionalPathPoint()
            cp.setName(f"p{i + 1}")
            cp.setParentFrame(frames[body])
            cp.set_location(osim.Vec3(*loc))
            cp.setCoordinate(coord)
            cp.set_range(0, point[2][0])
            cp.set_range(1, point[2][1])
            gp.updPathPointSet().adoptAndAppend(cp)
    for w in case["wraps"]:
        gp.addPathWrap(objects[w["object"]])
        pw = gp.getWrapSet().get(gp.getWrapSet().getSize() - 1)
        pw.set_method(w.get("method", "hybrid"))
        rng = w.get("range", (-1, -1))
        pw.set_range(0, rng[0])
        pw.set_range(1, rng[1])
    model.addForce(spring)
    state = model.initSystem()
    return model, state, gp


def cyl(name, body, quadrant="all", radius=0.03, length=0.2, translation=(0, 0, 0), rotation=(0, 0, 0)):
    return dict(kind="cylinder", name=name, body=body, quadrant=quadrant, radius=radius, length=length,
                translation=translation, rotation=rotation)


# A body on a pin about ground z; the path from a ground point over a wrap object at the pin to the arm. The
# segment passes the object when the arm points away from the ground point, so each sweep has both wrapped and
# free stretches.
A = (0.0, 0.15, 0.02)
B = (0.15, 0.0, -0.03)
PIN = dict(joint="pin", range=(-3.0, -0.3))
CASES = [
    dict(name="cylinder all", **PIN, wrapObjects=[cyl("c", "ground")], points=[("ground", A), ("arm", B)],
         wraps=[dict(object="c")]),
    dict(name="cylinder +x", **PIN, wrapObjects=[cyl("c", "ground", "x")], points=[("ground", A), ("arm", B)],
         wraps=[dict(object="c")]),
    dict(name="cylinder -y", **PIN, wrapObjects=[cyl("c", "ground", "-y")], points=[("ground", A), ("arm", B)],
         wraps=[dict(object="c")]),
    dict(name="cylinder -x tilted on the arm", **PIN,
         wrapObjects=[cyl("c", "arm", "-x", 0.025, 0.15, (0.01, 0.0, 0.0), (0.3, -0.2, 0.5))],
         points=[("ground", A), ("arm", B)], wraps=[dict(object="c")]),
    dict(name="cylinder short", **PIN, wrapObjects=[cyl("c", "ground", "all", 0.03, 0.03)],
         points=[("ground", (0.0, 0.15, 0.05)), ("arm", (0.15, 0.0, -0.04))], wraps=[dict(object="c")]),
    dict(name="cylinder range 2-3", **PIN, wrapObjects=[cyl("c", "ground", "+y")],
         points=[("ground", (-0.1, 0.2, 0.0)), ("ground", A), ("arm", B), ("arm", (0.25, 0.02, 0.0))],
         wraps=[dict(object="c", range=(2, 3))]),
    dict(name="cylinder range 1-2", **PIN, wrapObjects=[cyl("c", "ground")],
         points=[("ground", A), ("arm", B), ("arm", (0.25, 0.02, 0.0))], wraps=[dict(object="c", range=(1, 2))]),
    dict(name="cylinder slider", joint="slider", range=(-0.2, 0.2),
         wrapObjects=[cyl("c", "ground", "all", 0.03, 0.3, (0.0, 0.0, 0.0), (math.pi / 2, 0.0, 0.0))],
         points=[("ground", (-0.15, 0.02, 0.01)), ("arm", (0.1, -0.02, -0.01))], wraps=[dict(object="c")]),
    dict(name="sphere all", **PIN, wrapObjects=[dict(kind="sphere", name="s", body="ground", radius=0.03)],
         points=[("ground", A), ("arm", B)], wraps=[dict(object="s")]),
    dict(name="sphere +y", **PIN,
         wrapObjects=[dict(kind="sphere", name="s", body="ground", radius=0.03, quadrant="+y")],
         points=[("ground", A), ("arm", B)], wraps=[dict(object="s")]),
    dict(name="sphere -x on the arm", **PIN,
         wrapObjects=[dict(kind="sphere", name="s", body="arm", radius=0.025, quadrant="-x",
                           translation=(0.01, 0.005, 0.0))],
         points=[("ground", A), ("arm", B)], wraps=[dict(object="s")]),
]
# both points below a +y quadrant while the segment crosses under the centre: the path goes over the top, the
# long way (OpenSim's sphere then counts its arc as -(2 pi - angle) r)
for kind, shape, d in (("sphere", dict(radius=0.03), 0.0226), ("ellipsoid", dict(dimensions=(0.035, 0.03, 0.025)), 0.028)):
    CASES.append(dict(name=f"{kind} +y the long way", joint="slider", range=(-0.05, 0.05),
                      wrapObjects=[dict(kind=kind, name="s", body="ground", quadrant="+y", **shape)],
                      points=[("ground", (-0.1, -0.01, 0.0)), ("arm", (0.1, -0.012, 0.005))],
                      wraps=[dict(object="s")]))
    # close under it, so the path over the top turns more than half round: OpenSim's far-side wrap (for the
    # sphere a negative arc length, OpenSim's own)
    CASES.append(dict(name=f"{kind} +y far side", joint="slider", range=(-0.004, 0.004),
                      wrapObjects=[dict(kind=kind, name="s", body="ground", quadrant="+y", **shape)],
                      points=[("ground", (-d, -d, 0.0)), ("arm", (d, -d, 0.001))],
                      wraps=[dict(object="s")]))
for method in ("hybrid", "midpoint", "axial"):
    CASES.append(dict(name=f"ellipsoid {method}", **PIN,
                      wrapObjects=[dict(kind="ellipsoid", name="e", body="ground", dimensions=(0.04, 0.025, 0.03),
                                        rotation=(0.2, 0.1, -0.3))],
                      points=[("ground", A), ("arm", B)], wraps=[dict(object="e", method=method)]))
for quadrant in ("+x", "-y", "z", "-x"):
    CASES.append(dict(name=f"ellipsoid hybrid {quadrant}", **PIN,
                      wrapObjects=[dict(kind="ellipsoid", name="e", body="ground", dimensions=(0.035, 0.02, 0.025),
                                        quadrant=quadrant, rotation=(0.1, -0.2, 0.4))],
                      points=[("ground", A), ("arm", B)], wraps=[dict(object="e")]))
CASES += [
    # the path threads the torus' hole (ring about ground z) and wraps over its tube as the arm turns about y
    dict(name="torus all", joint="pin", range=(-1.2, 1.2), jointOrientation=(math.pi / 2, 0.0, 0.0),
         wrapObjects=[dict(kind="torus", name="t", body="ground", innerRadius=0.01, outerRadius=0.05,
                           translation=(0.02, 0.0, 0.0))],
         points=[("ground", (0.0, 0.0, 0.12)), ("arm", (0.03, -0.12, 0.0))], wraps=[dict(object="t")]),
    dict(name="torus +x", joint="pin", range=(-1.2, 1.2), jointOrientation=(math.pi / 2, 0.0, 0.0),
         wrapObjects=[dict(kind="torus", name="t", body="ground", innerRadius=0.01, outerRadius=0.05,
                           translation=(0.02, 0.0, 0.0), quadrant="+x")],
         points=[("ground", (0.0, 0.0, 0.12)), ("arm", (0.03, -0.12, 0.0))], wraps=[dict(object="t")]),
    # two wraps: the tangent points are refined and the passes repeat until the length settles
    dict(name="cylinder then ellipsoid", **PIN,
         wrapObjects=[cyl("c", "ground", "all", 0.02, 0.2, (0.0, 0.05, 0.0)),
                      dict(kind="ellipsoid", name="e", body="arm", dimensions=(0.03, 0.02, 0.025),
                           translation=(0.05, 0.0, 0.0))],
         points=[("ground", (0.0, 0.2, 0.02)), ("arm", (0.15, 0.0, -0.03))],
         wraps=[dict(object="c"), dict(object="e")]),
    # a conditional point on the arm, in the path for q in [-1.6, -0.9]; the wrap may use segment 1-2 only (1-based
    # indices count the point whether or not it is active), so without it nothing wraps
    dict(name="cylinder conditional point", **PIN, wrapObjects=[cyl("c", "ground")],
         points=[("ground", A), ("arm", B, (-1.6, -0.9)), ("arm", (0.25, 0.02, 0.0))],
         wraps=[dict(object="c", range=(1, 2))]),
    # the first wrap never touches the path and a path point lies inside the second's radius, so OpenSim swaps
    # their order after the first pass; nothing wraps
    dict(name="swapped wraps", **PIN,
         wrapObjects=[dict(kind="sphere", name="far", body="ground", radius=0.01, translation=(0.0, -0.5, 0.0)),
                      cyl("c", "arm", "all", 0.03, 0.2, (0.15, 0.0, 0.0))],
         points=[("ground", A), ("arm", B)], wraps=[dict(object="far"), dict(object="c")]),
    # one cylinder in two path wraps with ranges 1-2 and 2-3 (OpenSim compares wrap objects, not path wraps,
    # when it skips segments and sums lengths), and an inactive wrap object
    dict(name="one cylinder twice", **PIN, wrapObjects=[cyl("c", "ground")],
         points=[("ground", A), ("arm", B), ("arm", (0.25, 0.02, 0.0))],
         wraps=[dict(object="c", range=(1, 2)), dict(object="c", range=(2, 3))]),
    dict(name="cylinder inactive", **PIN, wrapObjects=[dict(cyl("c", "ground"), active=False)],
         points=[("ground", A), ("arm", B)], wraps=[dict(object="c")]),
    dict(name="two cylinders", **PIN,
         wrapObjects=[cyl("c1", "ground", "x", 0.02, 0.2, (0.0, 0.06, 0.0)),
                      cyl("c2", "arm", "all", 0.02, 0.2, (0.06, 0.0, 0.0))],
         points=[("ground", (0.0, 0.2, 0.02)), ("arm", (0.15, 0.0, -0.03))],
         wraps=[dict(object="c1"), dict(object="c2")]),
]


def run_case(case):
    model, state, gp = build_case(case)
    lo, hi = case["range"]
    samples = []
    for k in range(N_SWEEP):
        q = lo + (hi - lo) * k / (N_SWEEP - 1)
        samples.append(sample(model, state, {"path": gp}, ["q"], {"q": q}))
    wrapped = sum(1 for s in samples if s["paths"]["path"]["tangentPoints"])
    log(f"{case['name']}: {wrapped}/{len(samples)} samples wrapped")
    return {
        "name": case["name"],
        "coordinates": ["q"],
        "wrapObjects": all_wrap_objects(model),
        "paths": {"path": path_record(gp, state)},
        "samples": samples,
    }


def run_arm26(path):
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    coords = [cs.get(i).getName() for i in range(cs.getSize())]
    paths = {m: model.getMuscles().get(m).getGeometryPath() for m in ARM26_MUSCLES}
    rng = random.Random(SEED)
    samples = []
    for _ in range(N_ARM26):
        pose = {c: rng.uniform(cs.get(c).getRangeMin(), cs.get(c).getRangeMax()) for c in coords}
        samples.append(sample(model, state, paths, coords, pose))
    for m in ARM26_MUSCLES:
        wrapped = sum(1 for s in samples if s["paths"][m]["tangentPoints"])
        log(f"arm26 {m}: {wrapped}/{len(samples)} poses wrapped")
    return {
        "name": "arm26",
        "coordinates": coords,
        "wrapObjects": all_wrap_objects(model),
        "paths": {m: path_record(p, state) for m, p in paths.items()},
        "samples": samples,
    }


# Rajagopal et al. (2016)'s full-body model as opensim-core 4.6 ships it for its tests
# (Applications/opensense/test/model_Rajagopal2015_posed.osim: 80 Millard muscles, 40 WrapCylinders, 46
# PathWraps): the right leg's wrapped muscles at seeded random hip, knee and ankle angles.
RAJAGOPAL_COORDINATES = ("hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r", "ankle_angle_r")
N_RAJAGOPAL = 8


def run_rajagopal(path):
    model = osim.Model(path)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    muscles = model.getMuscles()
    paths = {}
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        if m.getName().endswith("_r") and m.getGeometryPath().getWrapSet().getSize() > 0:
            paths[m.getName()] = m.getGeometryPath()
    used_objects = {p.getWrapSet().get(k).get_wrap_object() for p in paths.values() for k in range(p.getWrapSet().getSize())}
    objects = [o for o in all_wrap_objects(model) if o["name"] in used_objects]
    bodies = {o["body"] for o in objects}
    for p in paths.values():
        pps = p.getPathPointSet()
        bodies |= {pps.get(k).getParentFrame().getName() for k in range(pps.getSize())}
    rng = random.Random(SEED + 2016)
    samples = []
    for _ in range(N_RAJAGOPAL):
        pose = {c: rng.uniform(cs.get(c).getRangeMin(), cs.get(c).getRangeMax()) for c in RAJAGOPAL_COORDINATES}
        samples.append(sample(model, state, paths, list(RAJAGOPAL_COORDINATES), pose, bodies))
    wrapped = {m: sum(1 for s in samples if s["paths"][m]["tangentPoints"]) for m in paths}
    log(f"rajagopal: {len(paths)} wrapped muscles, {sum(1 for w in wrapped.values() if w)} wrap at some pose")
    return {
        "name": "rajagopal",
        "coordinates": list(RAJAGOPAL_COORDINATES),
        "wrapObjects": objects,
        "paths": {m: path_record(p, state) for m, p in paths.items()},
        "samples": samples,
    }


# The thoracoscapular shoulder model of opensim-core 4.6's tests (OpenSim/Tests/shared/
# ThoracoscapularShoulderModel.osim; Seth et al. 2019): cylinders, ellipsoids and spheres, seven paths over two
# wraps. Its muscles without MovingPathPoints, at seeded poses within 0.3 rad of the default of every unlocked
# rotation; its PointConstraint is switched off, so computeMomentArm couples no coordinates (the wrapping does not
# depend on it).
SHOULDER_COORDINATES = ("scapula_upward_rot", "plane_elv", "shoulder_elv", "axial_rot")
N_SHOULDER = 6


def run_shoulder(path):
    model = osim.Model(path)
    constraints = model.getConstraintSet()
    for i in range(constraints.getSize()):
        constraints.get(i).set_isEnforced(False)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    muscles = model.getMuscles()
    paths = {}
    for i in range(muscles.getSize()):
        g = muscles.get(i).getGeometryPath()
        pps = g.getPathPointSet()
        plain = all(pps.get(k).getConcreteClassName() == "PathPoint" for k in range(pps.getSize()))
        if plain and g.getWrapSet().getSize() > 0:
            paths[muscles.get(i).getName()] = g
    free = [
        cs.get(i).getName()
        for i in range(cs.getSize())
        if not cs.get(i).get_locked() and cs.get(i).getMotionType() == 1
    ]
    rng = random.Random(SEED + 2019)
    samples = []
    for _ in range(N_SHOULDER):
        pose = {c: cs.get(c).getDefaultValue() + rng.uniform(-0.3, 0.3) for c in free}
        samples.append(sample(model, state, paths, list(SHOULDER_COORDINATES), pose))
    two = sum(1 for p in paths.values() if p.getWrapSet().getSize() > 1)
    log(f"shoulder: {len(paths)} wrapped muscles ({two} over two wraps)")
    return {
        "name": "shoulder",
        "coordinates": list(SHOULDER_COORDINATES),
        "wrapObjects": all_wrap_objects(model),
        "paths": {m: path_record(p, state) for m, p in paths.items()},
        "samples": samples,
    }


def main():
    import sys

    arm26 = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_ARM26
    if len(sys.argv) < 4:
        sys.exit(
            "usage: wrap.py ARM26.osim RAJAGOPAL.osim SHOULDER.osim (from opensim-core 4.6: "
            "Applications/opensense/test/model_Rajagopal2015_posed.osim, "
            "OpenSim/Tests/shared/ThoracoscapularShoulderModel.osim)"
        )
    rajagopal = os.path.abspath(sys.argv[2])
    shoulder = os.path.abspath(sys.argv[3])
    osim.Logger.setLevelString("error")
    cases = [run_case(c) for c in CASES]
    write_fixture(
        "wrap.json",
        {
            "opensim": osim.GetVersion(),
            "seed": SEED,
            "fd_step": FD_STEP,
            "cases": cases,
            "arm26": run_arm26(arm26),
            "rajagopal": run_rajagopal(rajagopal),
            "shoulder": run_shoulder(shoulder),
        },
    )


if __name__ == "__main__":
    main()
