"""How much of each MyoHand hand-intrinsic muscle's path its fibres take, and their median.

make-hand's NEW_MUSCLE_FIBRE_FRACTION (crates/tools/src/hand25/muscles.rs) is the median this
prints; it sets the passive curve of the 25-degree hand's new muscles. Needs what
moment_arms.py needs (its docstring says how); run from the repository root:

    PYTHONPATH=DIR python3 tests/myohand/fibre_fractions.py

A muscle's optimal fibre length is what MuJoCo's muscle model implies: its length range over
the operating range (`gainprm` 0.75-1.05 for MyoHand's forearm muscles), as MuJoCo defines
L0. The fraction is L0 over the tendon's length at MyoHand's zero pose, capped at 1.
"""

import statistics

import mujoco
from myo_sim.build.compose import build_spec

INTRINSIC = ("RI", "LU_RB", "UI_UB", "OP")


def main():
    model = build_spec("myohand_r").compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    fractions = []
    for i in range(model.nu):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, i).removesuffix("_r")
        if not name.startswith(INTRINSIC):
            continue
        low, high = model.actuator_lengthrange[i]
        r0, r1 = model.actuator_gainprm[i][:2]
        fibre = (high - low) / (r1 - r0)
        path = data.ten_length[model.actuator_trnid[i, 0]]
        fraction = min(1.0, fibre / path)
        fractions.append(fraction)
        print(f"{name:8} fibre {fibre * 1000:6.1f} mm  path {path * 1000:6.1f} mm  fraction {fraction:.2f}")
    print(f"median of {len(fractions)}: {statistics.median(fractions):.2f}")


if __name__ == "__main__":
    main()
