"""Muscle path geometry of OpenSim's distributed models and a synthetic one, as OpenSim 4.6 computes it
-> tests/fixtures/opensim/geometry_models.json (and the synthetic model, tests/fixtures/opensim/geometry_synthetic.osim).

Usage: .venv-osim/bin/python scripts/reference/geometry_models.py [models-dir] [opensim-core-dir]
       (defaults ../shared/opensim and ../opensim-core, a checkout of github.com/opensim-org/opensim-core)

Models: arm26, gait2354_simbody, Tug_of_War, Tug_of_War_Millard, gait2392_millard2012muscle (each licensed CC BY
3.0 in its own <credits>); from opensim-core (Apache License 2.0), squatToStand_3dof9musc (Rajagopal 2016 reduced
to 3 degrees of freedom and 9 Millard muscles over 25 wrap cylinders, with a patellofemoral coupler) and the
OpenSense Rajagopal_2015 (22 bodies, 39 coordinates, 2 couplers, no muscle: its body frames), Moco's
subject_walk_scaled (Rajagopal 2016 scaled: 80 muscles, 44 wrap objects, 2 couplers, MultiplierFunction axes); and
geometry_synthetic.osim, written here: every joint type these files lack (Pin,
Slider, Universal, Gimbal, Ball, Planar, Free, Weld, a CustomJoint of Polynomial, Multiplier and PiecewiseLinear functions), two
CoordinateCouplerConstraints (one chained on the other), ConditionalPathPoints, MovingPathPoints, and a cylinder,
a sphere and an ellipsoid wrapped over on those joints.
For every model, at its default pose and at seeded random poses (every unlocked independent coordinate uniform in
its range; each dependent coordinate set to its coupler's scale_factor * f(independent)): every coordinate's value,
every body's origin and rotation in ground, and per muscle the MTU length (GeometryPath.getLength) and the moment
arm (GeometryPath.computeMomentArm) about every independent coordinate where it is not zero. A muscle with a
PathWrapSet also gets its length and moment arms with every wrap object inactive (`no_wrap`), which checks its
path points apart from the wrapping.
"""

import math
import os
import random
import sys

import opensim as osim
from osim_common import CONST0, FIXTURE_DIR, LINEAR, REPO_ROOT, axis, coordinate, frame, log, write_fixture

SEED = 4600
MODELS = (
    ("arm26.osim", 20),
    ("gait2354_simbody.osim", 10),
    ("Tug_of_War.osim", 8),
    ("Tug_of_War_Millard.osim", 8),
    ("gait2392_millard2012muscle.osim", 10),
)
# Paths inside an opensim-core checkout.
CORE_MODELS = (
    ("Bindings/Python/tutorials/resources/Tutorial 8/squatToStand_3dof9musc.osim", 20),
    ("Bindings/Java/Matlab/OpenSenseExample/Rajagopal_2015.osim", 8),
    ("OpenSim/Examples/Moco/example3DWalking/subject_walk_scaled.osim", 8),
)
SYNTHETIC = "geometry_synthetic.osim"
N_SYNTHETIC = 30
# A moment arm below this (m) is recorded as zero (left out): the fixture stays small.
ZERO_ARM = 1e-12


def joint(kind, name, parent, child, coords, parent_offset, child_offset, extra=""):
    """A joint between offset frames on `parent` and `child` (bodies, or ground)."""
    ppath = "/ground" if parent == "ground" else f"/bodyset/{parent}"
    return f"""
        <{kind} name="{name}">
          <socket_parent_frame>{name}_parent</socket_parent_frame>
          <socket_child_frame>{name}_child</socket_child_frame>
          <coordinates>{"".join(coordinate(*c) for c in coords)}
          </coordinates>
          <frames>{frame(name + "_parent", ppath, *parent_offset)}{frame(name + "_child", "/bodyset/" + child, *child_offset)}
          </frames>{extra}
        </{kind}>"""


def body(name, mass, com, inertia, wraps=""):
    return f"""
        <Body name="{name}">
          <mass>{mass}</mass>
          <mass_center>{com}</mass_center>
          <inertia>{inertia}</inertia>
          <WrapObjectSet name="wrapobjectset"><objects>{wraps}</objects></WrapObjectSet>
        </Body>"""


def wrap_object(kind, name, translation, rotation, quadrant, size):
    return f"""
            <{kind} name="{name}">
              <active>true</active>
              <xyz_body_rotation>{rotation}</xyz_body_rotation>
              <translation>{translation}</translation>
              <quadrant>{quadrant}</quadrant>{size}
            </{kind}>"""


def path_wraps(*wraps):
    entries = "".join(
        f"""
              <PathWrap name="{muscle_name}-{obj}"><wrap_object>{obj}</wrap_object><method>{method}</method><range>-1 -1</range></PathWrap>"""
        for muscle_name, obj, method in wraps
    )
    return f"""
            <PathWrapSet><objects>{entries}
            </objects></PathWrapSet>"""


def custom_transform():
    """rotation1 = q_c1 (linear), rotation2 = polynomial of q_c2, rotation3 = 0; translation1 = multiplier of a
    polynomial of q_c1, translation2 = multiplier of a SimmSpline of q_c2, translation3 = piecewise linear of q_c1."""
    poly = '<PolynomialFunction name="function"><coefficients>0.3 -0.2 0.9 0.05</coefficients></PolynomialFunction>'
    mult_poly = (
        '<MultiplierFunction name="function"><function><PolynomialFunction name="function">'
        "<coefficients>0.01 0.02 -0.015</coefficients></PolynomialFunction></function>"
        "<scale>1.7</scale></MultiplierFunction>"
    )
    mult_spline = (
        '<MultiplierFunction name="function"><function><SimmSpline name="function">'
        "<x>-1.5 -0.5 0 0.7 1.5</x><y>-0.02 0.005 0.01 0.004 0.03</y></SimmSpline></function>"
        "<scale>-0.8</scale></MultiplierFunction>"
    )
    piecewise = (
        '<PiecewiseLinearFunction name="function"><x>-1.5 -0.3 0.4 1.5</x>'
        "<y>0.01 0.02 0.012 0.03</y></PiecewiseLinearFunction>"
    )
    return f"""
          <SpatialTransform>{axis("rotation1", "q_c1", "0.2 0.1 0.97", LINEAR)}{axis("rotation2", "q_c2", "1 0 0", poly)}{axis("rotation3", "", "0 1 0", CONST0)}{axis("translation1", "q_c1", "1 0 0", mult_poly)}{axis("translation2", "q_c2", "0 1 0", mult_spline)}{axis("translation3", "q_c1", "0 0 1", piecewise)}
          </SpatialTransform>"""


def path_point(name, body_name, location):
    return f"""
                <PathPoint name="{name}">
                  <socket_parent_frame>/bodyset/{body_name}</socket_parent_frame>
                  <location>{location}</location>
                </PathPoint>"""


def conditional_point(name, body_name, location, coord_path, lo, hi):
    return f"""
                <ConditionalPathPoint name="{name}">
                  <socket_parent_frame>/bodyset/{body_name}</socket_parent_frame>
                  <location>{location}</location>
                  <socket_coordinate>{coord_path}</socket_coordinate>
                  <range>{lo} {hi}</range>
                </ConditionalPathPoint>"""


def moving_point(name, body_name, coord_path):
    """x: SimmSpline, y: PolynomialFunction, z: LinearFunction, all of one coordinate."""
    return f"""
                <MovingPathPoint name="{name}">
                  <socket_parent_frame>/bodyset/{body_name}</socket_parent_frame>
                  <socket_x_coordinate>{coord_path}</socket_x_coordinate>
                  <socket_y_coordinate>{coord_path}</socket_y_coordinate>
                  <socket_z_coordinate>{coord_path}</socket_z_coordinate>
                  <x_location><SimmSpline name="function"><x>-2 -1 0 1 2</x><y>0.03 0.02 0.025 0.04 0.035</y></SimmSpline></x_location>
                  <y_location><PolynomialFunction name="function"><coefficients>0.01 -0.02 0.05</coefficients></PolynomialFunction></y_location>
                  <z_location><LinearFunction name="function"><coefficients>0.015 0.01</coefficients></LinearFunction></z_location>
                </MovingPathPoint>"""


def muscle(name, points, wraps=""):
    return f"""
        <Thelen2003Muscle name="{name}">
          <GeometryPath name="path">
            <PathPointSet>
              <objects>{"".join(points)}
              </objects>
            </PathPointSet>{wraps}
          </GeometryPath>
          <max_isometric_force>500</max_isometric_force>
          <optimal_fiber_length>0.1</optimal_fiber_length>
          <tendon_slack_length>0.1</tendon_slack_length>
        </Thelen2003Muscle>"""


def synthetic_model():
    """The synthetic model's XML: one body per joint type, hung in a tree from a free-floating base."""
    j = "/jointset"
    bodies = [
        body("base", 5, "0 0.05 0", "0.1 0.1 0.1 0 0 0"),
        body(
            "b_pin",
            1,
            "0 -0.1 0",
            "0.01 0.01 0.01 0 0 0",
            wrap_object("WrapCylinder", "pin_cyl", "0.0 -0.08 0.0", "0.3 0.2 0", "+x", "<radius>0.025</radius><length>0.1</length>"),
        ),
        body("b_univ", 1, "0 -0.1 0", "0.01 0.01 0.01 0 0 0"),
        body(
            "b_ball",
            1,
            "0.02 -0.1 0",
            "0.01 0.01 0.01 0 0 0",
            wrap_object("WrapSphere", "ball_sphere", "0.0 -0.12 0.0", "0 0 0", "all", "<radius>0.02</radius>"),
        ),
        body("b_slide", 1, "0 -0.05 0", "0.01 0.01 0.01 0 0 0"),
        body("b_weld", 1, "0 0 0", "0.01 0.01 0.01 0 0 0"),
        body(
            "b_custom",
            1,
            "0 -0.1 0",
            "0.01 0.01 0.01 0 0 0",
            wrap_object(
                "WrapEllipsoid", "custom_ell", "0.0 -0.05 0.0", "0.1 0.4 -0.2", "all", "<dimensions>0.03 0.02 0.025</dimensions>"
            ),
        ),
        body("b_gimbal", 1, "0 -0.1 0", "0.01 0.01 0.01 0 0 0"),
        body("b_planar", 1, "0 -0.1 0", "0.01 0.01 0.01 0 0 0"),
    ]
    joints = [
        joint(
            "FreeJoint",
            "free",
            "ground",
            "base",
            [
                ("q_rx", 0.1, -1, 1),
                ("q_ry", -0.2, -1, 1),
                ("q_rz", 0.3, -1, 1),
                ("q_tx", 0.1, -0.5, 0.5),
                ("q_ty", 1.0, 0.5, 1.5),
                ("q_tz", -0.1, -0.5, 0.5),
            ],
            ("0 0 0", "0 0 0"),
            ("0 0.02 0", "0.1 0 0"),
        ),
        joint(
            "PinJoint",
            "pin",
            "base",
            "b_pin",
            [("q_pin", 0.2, -1.5, 1.5)],
            ("0.05 -0.1 0.08", "0.3 -0.2 0.1"),
            ("0 0.1 0", "0 0 0.2"),
        ),
        joint(
            "UniversalJoint",
            "univ",
            "b_pin",
            "b_univ",
            [("q_u1", 0.1, -1.2, 1.2), ("q_u2", -0.3, -1.2, 1.2)],
            ("0 -0.2 0", "0 0.4 0"),
            ("0 0.08 0.01", "0.1 0.2 -0.1"),
        ),
        joint(
            "BallJoint",
            "ball",
            "base",
            "b_ball",
            [("q_b1", 0.2, -1, 1), ("q_b2", -0.1, -1, 1), ("q_b3", 0.4, -1, 1)],
            ("-0.05 -0.1 -0.08", "0 0 0.3"),
            ("0 0.1 0", "-0.2 0.1 0"),
        ),
        joint(
            "SliderJoint",
            "slide",
            "b_ball",
            "b_slide",
            [("q_s", 0.02, -0.1, 0.1)],
            ("0 -0.2 0", "0 0 -1.2"),
            ("0 0.05 0", "0 0.3 0"),
        ),
        joint("WeldJoint", "weld", "base", "b_weld", [], ("0 0.15 0", "0.2 0.1 0.3"), ("0.01 0 0", "0 0 0")),
        joint(
            "CustomJoint",
            "custom",
            "b_weld",
            "b_custom",
            [("q_c1", 0, -1.5, 1.5), ("q_c2", 0, -1.5, 1.5)],
            ("0 0.1 0.05", "0 0.2 0"),
            ("0 0.1 0", "0 0 0"),
            custom_transform(),
        ),
        joint(
            "GimbalJoint",
            "gimbal",
            "b_custom",
            "b_gimbal",
            [("q_g1", 0.3, -1, 1), ("q_g2", 0.2, -1, 1), ("q_g3", -0.4, -1, 1)],
            ("0 -0.2 0", "0.1 0 0"),
            ("0 0.1 0", "0 0 0.1"),
        ),
        joint(
            "PlanarJoint",
            "planar",
            "base",
            "b_planar",
            [("q_p", 0.2, -1, 1), ("q_px", 0.01, -0.05, 0.05), ("q_py", -0.02, -0.05, 0.05)],
            ("0.1 0 0", "0.5 0 0"),
            ("0 0.1 0", "0 0 0"),
        ),
    ]
    # q_c1 = 1.5 * 2 * (0.4 q_pin^2 + 0.8 q_pin - 0.1) (MultiplierFunction of a PolynomialFunction, scale_factor 1.5);
    # q_c2 = -0.6 q_c1 + 0.2 (chained on the first).
    couplers = f"""
        <CoordinateCouplerConstraint name="pin_to_c1">
          <isEnforced>true</isEnforced>
          <coupled_coordinates_function>
            <MultiplierFunction name="function"><function><PolynomialFunction name="function"><coefficients>0.4 0.8 -0.1</coefficients></PolynomialFunction></function><scale>2</scale></MultiplierFunction>
          </coupled_coordinates_function>
          <independent_coordinate_names>q_pin</independent_coordinate_names>
          <dependent_coordinate_name>q_c1</dependent_coordinate_name>
          <scale_factor>1.5</scale_factor>
        </CoordinateCouplerConstraint>
        <CoordinateCouplerConstraint name="c1_to_c2">
          <isEnforced>true</isEnforced>
          <coupled_coordinates_function>
            <LinearFunction name="function"><coefficients>-0.6 0.2</coefficients></LinearFunction>
          </coupled_coordinates_function>
          <independent_coordinate_names>q_c1</independent_coordinate_names>
          <dependent_coordinate_name>q_c2</dependent_coordinate_name>
        </CoordinateCouplerConstraint>"""
    muscles = [
        # Pin and Universal, a conditional point active for q_pin in [-0.5, 0.6].
        muscle(
            "m_pin_univ",
            [
                path_point("a1", "base", "0.04 0.0 0.05"),
                conditional_point("a2", "b_pin", "0.03 0.02 0.02", f"{j}/pin/q_pin", -0.5, 0.6),
                path_point("a3", "b_pin", "-0.02 -0.15 0.01"),
                path_point("a4", "b_univ", "0.01 -0.05 0.03"),
            ],
        ),
        # Ball then Slider, a moving point on the ball's body driven by the slider.
        muscle(
            "m_ball_slide",
            [
                path_point("b1", "base", "-0.03 -0.05 -0.02"),
                moving_point("b2", "b_ball", f"{j}/slide/q_s"),
                path_point("b3", "b_slide", "0.02 -0.03 0.01"),
            ],
            path_wraps(("m_ball_slide", "ball_sphere", "hybrid")),
        ),
        # The coupled CustomJoint and the Gimbal: moment arms about q_pin come through the couplers alone.
        muscle(
            "m_custom_gimbal",
            [
                path_point("c1", "b_weld", "0.03 0.02 0.04"),
                conditional_point("c2", "b_custom", "0.02 0.0 0.03", f"{j}/gimbal/q_g1", -0.2, 1.0),
                path_point("c3", "b_custom", "-0.01 -0.1 0.02"),
                moving_point("c4", "b_gimbal", f"{j}/pin/q_pin"),
            ],
        ),
        # Across Pin and the coupled CustomJoint at once (both shares about q_pin), and the Free root from ground.
        muscle(
            "m_pin_custom",
            [
                path_point("d0", "b_planar", "0.0 0.02 0.01"),
                path_point("d1", "b_pin", "0.02 -0.1 0.0"),
                path_point("d2", "b_custom", "0.01 -0.05 -0.02"),
            ],
            path_wraps(("m_pin_custom", "pin_cyl", "hybrid"), ("m_pin_custom", "custom_ell", "midpoint")),
        ),
        muscle(
            "m_ground_planar",
            [
                '\n                <PathPoint name="e1"><socket_parent_frame>/ground</socket_parent_frame><location>0.2 0.5 0.1</location></PathPoint>',
                path_point("e2", "b_planar", "0.03 -0.05 0.02"),
            ],
        ),
    ]
    actuator = """
        <CoordinateActuator name="pin_torque">
          <coordinate>q_pin</coordinate>
          <optimal_force>50</optimal_force>
        </CoordinateActuator>"""
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="geometry_synthetic">
    <credits>Written by scripts/reference/geometry_models.py to check each joint type, coupler and path point against OpenSim 4.6.</credits>
    <gravity>0 -9.80665 0</gravity>
    <BodySet name="bodyset">
      <objects>{"".join(bodies)}
      </objects>
    </BodySet>
    <JointSet name="jointset">
      <objects>{"".join(joints)}
      </objects>
    </JointSet>
    <ConstraintSet name="constraintset">
      <objects>{couplers}
      </objects>
    </ConstraintSet>
    <ForceSet name="forceset">
      <objects>{"".join(muscles)}{actuator}
      </objects>
    </ForceSet>
  </Model>
</OpenSimDocument>
"""


def load(path):
    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    state = model.initSystem()
    return model, state


def couplers_of(model):
    """[(dependent, independent, scale_factor, function)] in an order where an independent one is set first."""
    out = []
    cs = model.getConstraintSet()
    for i in range(cs.getSize()):
        cc = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
        if cc is None or not cc.isEnforced(model.getWorkingState()):
            continue
        names = cc.getIndependentCoordinateNames()
        assert names.getSize() == 1, cc.getName()
        scale = float(cc.getPropertyByName("scale_factor").toString())
        out.append((cc.getDependentCoordinateName(), names.get(0), scale, cc.getFunction()))
    ordered = []
    while out:
        k = next(i for i, c in enumerate(out) if all(o[0] != c[1] for o in out if o is not c))
        ordered.append(out.pop(k))
    return ordered


def random_pose(rng, model, couplers):
    cs = model.getCoordinateSet()
    dependent = {c[0] for c in couplers}
    pose = {}
    for i in range(cs.getSize()):
        c = cs.get(i)
        name = c.getName()
        if name in dependent or c.getDefaultLocked():
            pose[name] = c.getDefaultValue()
        else:
            pose[name] = rng.uniform(c.getRangeMin(), c.getRangeMax())
    return pose


def default_pose(model):
    cs = model.getCoordinateSet()
    return {cs.get(i).getName(): cs.get(i).getDefaultValue() for i in range(cs.getSize())}


def apply_couplers(pose, couplers):
    for dep, ind, scale, fn in couplers:
        x = osim.Vector(1, pose[ind])
        pose[dep] = scale * fn.calcValue(x)


def set_pose(model, state, pose):
    cs = model.getCoordinateSet()
    for name, value in pose.items():
        cs.get(name).setValue(state, value, False)
    for i in range(cs.getSize()):
        cs.get(i).setSpeedValue(state, 0.0)
    model.realizePosition(state)


def body_frames(model, state):
    out = {}
    bs = model.getBodySet()
    for i in range(bs.getSize()):
        t = bs.get(i).getTransformInGround(state)
        p = t.p()
        r = t.R()
        out[bs.get(i).getName()] = {
            "origin": [p.get(0), p.get(1), p.get(2)],
            "rotation": [r.get(a, b) for a in range(3) for b in range(3)],
        }
    return out


def geometry(model, state, independent):
    cs = model.getCoordinateSet()
    muscles = model.getMuscles()
    out = {}
    for k in range(muscles.getSize()):
        path = muscles.get(k).getGeometryPath()
        arms = {}
        for c in independent:
            r = path.computeMomentArm(state, cs.get(c))
            if abs(r) > ZERO_ARM:
                arms[c] = r
        out[muscles.get(k).getName()] = {"length": path.getLength(state), "moment_arms": arms}
    return out


def wrapped_muscles(model):
    muscles = model.getMuscles()
    return [
        muscles.get(k).getName()
        for k in range(muscles.getSize())
        if muscles.get(k).getGeometryPath().getWrapSet().getSize() > 0
    ]


def deactivate_wraps(model):
    """Every wrap object of every body (and the ground) inactive."""
    frames = [model.getGround()] + [model.getBodySet().get(i) for i in range(model.getBodySet().getSize())]
    for f in frames:
        ws = f.getWrapObjectSet()
        for i in range(ws.getSize()):
            ws.get(i).set_active(False)


def measure_model(path, n_random, rng):
    model, state = load(path)
    couplers = couplers_of(model)
    dependent = {c[0] for c in couplers}
    cs = model.getCoordinateSet()
    independent = [cs.get(i).getName() for i in range(cs.getSize()) if cs.get(i).getName() not in dependent]
    wrapped = wrapped_muscles(model)
    bare = None
    if wrapped:
        bare, bare_state = load(path)
        deactivate_wraps(bare)
        bare_state = bare.initSystem()
    poses = [("default", default_pose(model))]
    for k in range(n_random):
        poses.append((f"random{k}", random_pose(rng, model, couplers)))
    out = []
    for label, pose in poses:
        apply_couplers(pose, couplers)
        set_pose(model, state, pose)
        entry = {
            "label": label,
            "coordinates": dict(pose),
            "bodies": body_frames(model, state),
            "muscles": geometry(model, state, independent),
        }
        if bare is not None:
            set_pose(bare, bare_state, pose)
            plain = geometry(bare, bare_state, independent)
            entry["no_wrap"] = {m: plain[m] for m in wrapped}
        out.append(entry)
    return {
        "model": os.path.basename(path),
        "independent": independent,
        "couplers": [{"dependent": d, "independent": i, "scale_factor": s} for d, i, s, _ in couplers],
        "wrapped": wrapped,
        "poses": out,
    }


def main():
    models_dir = (
        os.path.abspath(sys.argv[1])
        if len(sys.argv) > 1
        else os.path.abspath(os.path.join(REPO_ROOT, "..", "shared", "opensim"))
    )
    core_dir = (
        os.path.abspath(sys.argv[2])
        if len(sys.argv) > 2
        else os.path.abspath(os.path.join(REPO_ROOT, "..", "opensim-core"))
    )
    synthetic_path = os.path.join(FIXTURE_DIR, SYNTHETIC)
    with open(synthetic_path, "w") as f:
        f.write(synthetic_model())
    log(f"wrote {synthetic_path}")
    rng = random.Random(SEED)
    results = []
    for name, n in MODELS:
        log(f"{name}: {n} random poses")
        results.append(measure_model(os.path.join(models_dir, name), n, rng))
    for rel, n in CORE_MODELS:
        log(f"{rel}: {n} random poses")
        results.append(measure_model(os.path.join(core_dir, rel), n, rng))
    log(f"{SYNTHETIC}: {N_SYNTHETIC} random poses")
    results.append(measure_model(synthetic_path, N_SYNTHETIC, rng))
    for r in results:
        assert all(math.isfinite(p["muscles"][m]["length"]) for p in r["poses"] for m in p["muscles"])
    write_fixture(
        "geometry_models.json",
        {
            "opensim_version": osim.GetVersion(),
            "generator": "scripts/reference/geometry_models.py",
            "seed": SEED,
            "models": results,
        },
    )


if __name__ == "__main__":
    main()
