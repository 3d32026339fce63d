"""MyoHand's moment arms about the joints it shares with the 25-degree hand, as committed data.

Writes tests/data/myohand-moment-arms.csv, which the model's integration tests
(crates/model/tests/integration/myohand_arms.rs) hold the 25-degree hand's moment arms to.

Needs MuJoCo's MyoHand: `pip install mujoco==4.0.0`, and the myo-sim 0.2.3 wheel unpacked
(`pip download --no-deps myo-sim==0.2.3 -d W && unzip W/*.whl -d DIR`). Run from the
repository root:

    PYTHONPATH=DIR python3 tests/myohand/moment_arms.py

How the numbers are made:
- MyoHand is myo-sim's `myohand_r` (the arm model pruned to the hand; a right hand, where ours
  is a left one: moment arms about anatomically named joints do not change sign under the
  mirror, so they compare directly once each joint's sign convention is mapped, below).
- One joint at a time moves from MyoHand's zero pose (every other joint at zero), to the
  angles listed per joint below, which are offsets from each model's own zero (MyoHand's zero
  pose; our rest pose): a locked single-joint sweep.
- A moment arm is -dL/dq of the tendon's length, by central differences (h = 1e-4 rad), in mm
  per radian of *our* joint's angle, so a positive arm turns our joint positively.
- A row is written for every muscle-joint pair whose MyoHand tendon crosses the joint (a
  nonzero arm somewhere in the sweep).
"""

import csv
import math
import re
import sys
from pathlib import Path

import mujoco
from myo_sim.build.compose import build_spec

# Our joint -> (MyoHand joint, sign, reference muscle whose arm anatomy fixes the sign).
# A MyoHand angle is `sign` times ours. The script stops if a reference muscle's arm has the
# wrong sign, so a wrong entry here cannot pass unnoticed.
JOINTS = {
    "forearm.pronation": ("pro_sup", 1, "PT", "pronates"),
    "wrist.flexion": ("flexion", 1, "FCR", "flexes"),
    "wrist.abduction": ("deviation", 1, "ECRL", "deviates radially"),
    "thumb.cmc_flexion": ("cmc_flexion", -1, "OP", "flexes"),
    "thumb.cmc_abduction": ("cmc_abduction", 1, "APL", "abducts"),
    "thumb.mcp": ("mp_flexion", -1, "FPL", "flexes"),
    "thumb.ip": ("ip_flexion", -1, "FPL", "flexes"),
}
for n, digit in enumerate(["index", "middle", "ring", "little"], start=2):
    JOINTS[f"{digit}.mcp"] = (f"mcp{n}_flexion", 1, f"FDS{n}", "flexes")
    JOINTS[f"{digit}.pip"] = (f"pm{n}_flexion", 1, f"FDS{n}", "flexes")
    JOINTS[f"{digit}.dip"] = (f"md{n}_flexion", 1, f"FDP{n}", "flexes")
# MyoHand's CMC flexion is positive in extension (EPL and EPB positive, OP and FPL negative).
# MyoHand's MCP abduction is positive radially for every digit; ours is positive away from the
# middle finger (radially for the index and middle, ulnarly for the ring and little).
JOINTS["index.mcp_abduction"] = ("mcp2_abduction", 1, "RI2", "abducts")
JOINTS["middle.mcp_abduction"] = ("mcp3_abduction", 1, "RI3", "abducts")
JOINTS["ring.mcp_abduction"] = ("mcp4_abduction", -1, "UI_UB4", "abducts")
JOINTS["little.mcp_abduction"] = ("mcp5_abduction", -1, "RI5", "adducts")

# Our muscle -> MyoHand's muscle (tendon `<name>_tendon_r`). Both slips of a split extensor map
# to the one MyoHand tendon. Our `sup` has no counterpart in MyoHand (the arm model's SUP is
# pruned from the hand), nor have apb, fpb, adp, adm, fdm and odm.
MUSCLES = {
    "mla007": "EPL", "mla008_thumb": "EPB", "mla013": "FPL",
    "mla005k": "EDC2", "mla005r": "EDC2", "mla011d": "FDP2", "mla012l": "FDS2",
    "mla005c": "EDC3", "mla005g": "EDC3", "mla011a": "FDP3", "mla012a": "FDS3",
    "mla005n": "EDC4", "mla005p": "EDC4", "mla011c": "FDP4", "mla012k": "FDS4",
    "mha007c": "EDM", "mha007a": "EDM", "mla011b": "FDP5", "mla012u": "FDS5",
    "mla002": "ECRL", "mha003": "APL", "mla003": "ECRB", "mla004": "ECU",
    "mla008_wrist": "FCR", "mla010": "FCU",
    "apl": "APL", "pt": "PT", "pq": "PQ", "op": "OP",
    "di1": "RI2", "di2": "RI3", "di3": "UI_UB3", "di4": "UI_UB4",
    "pi1": "UI_UB2", "pi2": "RI4", "pi3": "RI5",
    "lu1": "LU_RB2", "lu2": "LU_RB3", "lu3": "LU_RB4", "lu4": "LU_RB5",
}

# Our joints' ranges (degrees from rest), read from the model file. Each side of the range at
# least 10 degrees wide is sampled at its middle and at 90 % of its end, beside rest.
MODEL = Path("assets/hand/hand25.yaml")


def our_ranges():
    """Each joint's range as the model file gives it: `{name: J, ..., range: [low, high]...}`."""
    found = re.findall(r"\{name: ([a-z.0-9_]+), .*?range: \[([-0-9.]+), ([-0-9.]+)\]", MODEL.read_text())
    return {name: (float(low), float(high)) for name, low, high in found}


STEP = 1e-4


def sweep_angles(low, high):
    """Rest, and the middle and 90 % point of each side of the range at least 10 degrees wide."""
    angles = [0.0]
    for end in (low, high):
        if abs(end) >= 10:
            angles += [round(end / 2, 1), round(0.9 * end, 1)]
    return sorted(angles)


def main():
    model = build_spec("myohand_r").compile()
    data = mujoco.MjData(model)

    def lengths(joint, angle):
        data.qpos[:] = 0
        data.qpos[model.jnt_qposadr[joint]] = angle
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        return data.ten_length.copy()

    ranges = our_ranges()
    rows = []
    for ours, (theirs, sign, reference, action) in JOINTS.items():
        joint = model.joint(theirs + "_r").id
        for angle in sweep_angles(*ranges[ours]):
            q = sign * math.radians(angle)
            plus, minus = lengths(joint, q + STEP), lengths(joint, q - STEP)
            arms = {}
            for muscle, tendon in MUSCLES.items():
                t = model.tendon(tendon + "_tendon_r").id
                # mm per radian of our angle: dq_theirs = sign dq_ours.
                arms[muscle] = -sign * 1000 * (plus[t] - minus[t]) / (2 * STEP)
            rows.append((ours, angle, arms))
        rest = next(arms for joint_name, angle, arms in rows if joint_name == ours and angle == 0)
        ref = next(m for m, t in MUSCLES.items() if t == reference)
        wanted = -1 if action in ("adducts",) else 1
        if rest[ref] * wanted <= 0:
            sys.exit(f"{ours}: MyoHand's {reference} should have a {'negative' if wanted < 0 else 'positive'} arm ({action}), has {rest[ref]:.2f} mm: fix the sign")

    crossing = {
        (joint, muscle)
        for joint, _, arms in rows
        for muscle, arm in arms.items()
        if abs(arm) > 1e-3
    }
    out = Path("tests/data/myohand-moment-arms.csv")
    with out.open("w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        f.write("# MyoHand (myo-sim 0.2.3, myohand_r, MuJoCo 4.0.0) moment arms in mm per radian of our joints, by tests/myohand/moment_arms.py\n")
        w.writerow(["joint", "angle_deg", "muscle", "myohand_muscle", "myohand_arm_mm"])
        for joint, angle, arms in rows:
            for muscle, arm in arms.items():
                if (joint, muscle) in crossing:
                    w.writerow([joint, f"{angle:.1f}", muscle, MUSCLES[muscle], f"{arm:.3f}"])
    print(f"wrote {out}: {sum(1 for _ in out.open()) - 2} rows, {len(crossing)} pairs")


if __name__ == "__main__":
    main()
