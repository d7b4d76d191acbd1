"""Joints on chained PhysicalOffsetFrames, as OpenSim 4.6 places their bodies
-> tests/fixtures/opensim/frames_chained.osim (the model, written here) and tests/fixtures/opensim/frames.json.

Usage: .venv-osim/bin/python scripts/reference/frames.py   (~1 s)

Three bodies on three joints, two of them on frames that stand on other frames: a PinJoint from the ground whose
parent frame is one of the joint's frames on another of them (socket_parent "../pin_base"); a PinJoint between two
bodies without frames; a BallJoint whose parent frame is a frame of the model's components on a frame in a body's
components whose socket_parent is ".." (its body). Per pose (the default and seeded random ones): every body's origin and rotation in ground.
"""

import random

import opensim as osim
from osim_common import CONST0, LINEAR, axis, body_frames, coordinate, frame, log, unit_body, write_fixture, write_model

SEED = 4601
N_POSES = 6
MODEL = "frames_chained.osim"


def model_xml():
    b_components = f"""
          <components>{frame("b_mount", "..", "0.03 -0.25 0.02", "0.2 -0.1 0.4")}
          </components>"""
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
  <Model name="frames_chained">
    <gravity>0 -9.80665 0</gravity>
    <BodySet>
      <objects>{unit_body("a")}{unit_body("b", b_components)}{unit_body("c")}
      </objects>
    </BodySet>
    <components>{frame("b_ball_parent", "/bodyset/b/b_mount", "0.01 0.02 -0.03", "-0.3 0.25 0.1")}
    </components>
    <JointSet>
      <objects>
        <PinJoint name="pin">
          <socket_parent_frame>pin_parent</socket_parent_frame>
          <socket_child_frame>pin_child</socket_child_frame>
          <coordinates>{coordinate("q_pin", 0.3, -2, 2)}
          </coordinates>
          <frames>{frame("pin_base", "/ground", "0.1 1.2 -0.05", "0.1 0.2 -0.3")}{frame("pin_parent", "../pin_base", "0.02 -0.04 0.06", "0.5 -0.2 0.7")}{frame("pin_child", "/bodyset/a", "0 0.1 0", "0 0 0.2")}
          </frames>
        </PinJoint>
        <PinJoint name="ab">
          <socket_parent_frame>/bodyset/a</socket_parent_frame>
          <socket_child_frame>/bodyset/b</socket_child_frame>
          <coordinates>{coordinate("q_ab", -0.4, -2, 2)}
          </coordinates>
        </PinJoint>
        <BallJoint name="ball">
          <socket_parent_frame>/b_ball_parent</socket_parent_frame>
          <socket_child_frame>ball_child</socket_child_frame>
          <coordinates>{coordinate("q_b1", 0.1, -1, 1)}{coordinate("q_b2", -0.2, -1, 1)}{coordinate("q_b3", 0.3, -1, 1)}
          </coordinates>
          <frames>{frame("ball_child", "/bodyset/c", "0 0.05 0", "0.3 0 0")}
          </frames>
        </BallJoint>
      </objects>
    </JointSet>
  </Model>
</OpenSimDocument>
"""


def main():
    model, state = write_model(MODEL, model_xml())
    cs = model.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    rng = random.Random(SEED)
    poses = []
    for k in range(N_POSES + 1):
        values = {n: cs.get(n).getDefaultValue() for n in names}
        if k > 0:
            values = {n: rng.uniform(cs.get(n).getRangeMin(), cs.get(n).getRangeMax()) for n in names}
        for n, v in values.items():
            cs.get(n).setValue(state, v, False)
        model.realizePosition(state)
        poses.append({"label": "default" if k == 0 else f"random {k}", "coordinates": values,
                      "bodies": body_frames(model, state)})
    write_fixture(
        "frames.json",
        {"opensim_version": osim.GetVersion(), "generator": "scripts/reference/frames.py", "seed": SEED,
         "model": MODEL, "poses": poses},
    )
    log(f"{MODEL}: {len(poses)} poses")


if __name__ == "__main__":
    main()
