"""StationDefinedFrames and coordinate names that repeat across joints, as OpenSim 4.6 places the bodies
-> tests/fixtures/opensim/frames_stations.osim (the model, written here) and tests/fixtures/opensim/station_frames.json.

Usage: .venv-osim/bin/python scripts/reference/station_frames.py [opensim-core-dir]   (~1 s)
       (opensim-core-dir: a checkout of github.com/opensim-org/opensim-core, ../opensim-core by default, for its
       OpenSim/Simulation/Test/StationDefinedFrames_Advanced.osim, which this copies to
       tests/fixtures/opensim/StationDefinedFrames_Advanced.osim; Apache License 2.0)

frames_stations: a pendulum on a StationDefinedFrame of ground stations (the default axes), a ball joint from
a StationDefinedFrame whose stations stand on the body and on an offset frame on it (ab_axis -z, ab_x_ac_axis x,
origin at point C), and a pin joint below from a frame whose ab_x_ac_axis "w" OpenSim cannot parse (it falls
back to the axis after ab_axis's, with a warning). The two pin joints each name their coordinate "q"; a
CoordinateActuator names "q", which OpenSim finds by name in the CoordinateSet: the first joint's (a path is no
name there: "/jointset/pin2/q" is refused as an invalid coordinate). StationDefinedFrames_Advanced: opensim-core's own, two FreeJoints
whose coordinates repeat their names (rx, rz, tx, ty, tz), their frames placed by stations on offset frames.
Per model and pose (the default and seeded random ones): every coordinate's value by its path, every body's origin
and rotation in ground; per StationDefinedFrame its base frame and its transform there.
"""

import os
import random
import shutil
import sys

import opensim as osim
from osim_common import FIXTURE_DIR, REPO_ROOT, body_frames, coordinate, frame, log, unit_body, write_fixture, write_model

SEED = 4602
N_POSES = 6
MODEL = "frames_stations.osim"
ADVANCED = "OpenSim/Simulation/Test/StationDefinedFrames_Advanced.osim"
DEFAULT_CORE = os.path.abspath(os.path.join(REPO_ROOT, "..", "opensim-core"))


def body(name, components=""):
    return unit_body(name, components, "0.01 0.012 0.009 0 0 0")


def station(name, parent, location):
    return f"""
            <Station name="{name}">
              <socket_parent_frame>{parent}</socket_parent_frame>
              <location>{location}</location>
            </Station>"""


def sdf(name, a, b, c, origin, ab_axis=None, ab_x_ac_axis=None):
    axes = "".join(
        f"\n              <{tag}>{value}</{tag}>"
        for tag, value in (("ab_axis", ab_axis), ("ab_x_ac_axis", ab_x_ac_axis))
        if value is not None
    )
    return f"""
            <StationDefinedFrame name="{name}">
              <socket_point_a>{a}</socket_point_a>
              <socket_point_b>{b}</socket_point_b>
              <socket_point_c>{c}</socket_point_c>
              <socket_origin_point>{origin}</socket_origin_point>{axes}
            </StationDefinedFrame>"""


def model_xml():
    a_components = f"""
          <components>{frame("a_mount", "..", "0.02 -0.3 0.01", "0.3 -0.2 0.5")}{station("a1", "..", "0.05 -0.2 0.03")}{station("a2", "..", "-0.04 -0.25 0.06")}{station("a3", "../a_mount", "0.01 0.02 -0.05")}
          </components>"""
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="frames_stations">
    <gravity>0 -9.80665 0</gravity>
    <BodySet>
      <objects>{body("a", a_components)}{body("b")}{body("c")}
      </objects>
    </BodySet>
    <components>{station("g1", "/ground", "0.1 1.2 0")}{station("g2", "/ground", "0.12 1.25 0.3")}{station("g3", "/ground", "-0.2 1.1 0.05")}{station("g4", "/ground", "0 1.3 -0.02")}{sdf("g_sdf", "/g1", "/g2", "/g3", "/g4")}{sdf("a_sdf", "/bodyset/a/a1", "/bodyset/a/a2", "/bodyset/a/a3", "/bodyset/a/a3", "-z", "x")}{station("b1", "/bodyset/b", "0 -0.1 0")}{station("b2", "/bodyset/b", "0.03 -0.22 0.01")}{station("b3", "/bodyset/b", "-0.05 -0.18 0.04")}{sdf("b_sdf", "/b1", "/b2", "/b3", "/b2", "y", "w")}
    </components>
    <JointSet>
      <objects>
        <PinJoint name="pin">
          <socket_parent_frame>/g_sdf</socket_parent_frame>
          <socket_child_frame>/bodyset/a</socket_child_frame>
          <coordinates>{coordinate("q", 0.3, -2, 2)}
          </coordinates>
        </PinJoint>
        <BallJoint name="ball">
          <socket_parent_frame>/a_sdf</socket_parent_frame>
          <socket_child_frame>/bodyset/b</socket_child_frame>
          <coordinates>{coordinate("b1", 0.1, -1, 1)}{coordinate("b2", -0.2, -1, 1)}{coordinate("b3", 0.3, -1, 1)}
          </coordinates>
        </BallJoint>
        <PinJoint name="pin2">
          <socket_parent_frame>/b_sdf</socket_parent_frame>
          <socket_child_frame>/bodyset/c</socket_child_frame>
          <coordinates>{coordinate("q", -0.5, -2, 2)}
          </coordinates>
        </PinJoint>
      </objects>
    </JointSet>
    <ForceSet>
      <objects>
        <CoordinateActuator name="q_torque">
          <coordinate>q</coordinate>
          <optimal_force>10</optimal_force>
        </CoordinateActuator>
      </objects>
    </ForceSet>
  </Model>
</OpenSimDocument>
"""


def record(model, state, rng):
    cs = model.getCoordinateSet()
    coords = [cs.get(i) for i in range(cs.getSize())]
    poses = []
    for k in range(N_POSES + 1):
        values = {c.getAbsolutePathString(): c.getDefaultValue() for c in coords}
        if k > 0:
            values = {
                c.getAbsolutePathString(): rng.uniform(max(c.getRangeMin(), -1.5), min(c.getRangeMax(), 1.5))
                for c in coords
            }
        for c in coords:
            # OpenSim leaves a locked coordinate where it is (StationDefinedFrames_Advanced locks ten of its twelve).
            c.setLocked(state, False)
            c.setValue(state, values[c.getAbsolutePathString()], False)
        model.realizePosition(state)
        poses.append({"label": "default" if k == 0 else f"random {k}", "coordinates": values,
                      "bodies": body_frames(model, state)})
    frames = {}
    for f in model.getComponentsList():
        if f.getConcreteClassName() != "StationDefinedFrame":
            continue
        sdf_frame = osim.StationDefinedFrame.safeDownCast(f)
        t = sdf_frame.findTransformInBaseFrame()
        p, r = t.p(), t.R()
        frames[f.getName()] = {
            "base": sdf_frame.findBaseFrame().getName(),
            "origin": [p.get(j) for j in range(3)],
            "rotation": [r.get(i2, j) for i2 in range(3) for j in range(3)],
        }
    return {"poses": poses, "station_frames": frames}


def main():
    core = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_CORE
    rng = random.Random(SEED)
    out = {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/station_frames.py", "seed": SEED,
           "models": {}}
    model, state = write_model(MODEL, model_xml())
    out["models"][MODEL] = record(model, state, rng)
    advanced = os.path.join(FIXTURE_DIR, os.path.basename(ADVANCED))
    shutil.copyfile(os.path.join(core, ADVANCED), advanced)
    osim.Logger.setLevelString("error")
    model = osim.Model(advanced)
    out["models"][os.path.basename(ADVANCED)] = record(model, model.initSystem(), rng)
    write_fixture("station_frames.json", out)
    for name, m in out["models"].items():
        log(f"{name}: {len(m['poses'])} poses, {len(m['station_frames'])} station-defined frames")


if __name__ == "__main__":
    main()
