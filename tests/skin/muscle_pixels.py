"""How much muscle shows through an opaque skin: pixels per library pose and camera preset.

Renders every named pose that fits the model (`hand-render poses` lists them; reached by the
controller from rest) from each preset at 480x270 with
`skin: opaque` in pure green, and counts the pixels that are muscle: red or blue over green by
more than 40 (the activation map runs slate blue to red; lit green skin, ivory bone and the
background never are). Needs Pillow and numpy, and a built binary. Run from the repository root:

    cargo build --release
    python3 tests/skin/muscle_pixels.py [MODEL,...]   # thesis,hand25 by default; a path works too

Prints each view that shows muscle, then per model the total and the worst view.
"""

import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

BINARY = os.path.join("target", "release", "hand-render")
PRESETS = ["dorsal", "palmar", "radial", "ulnar", "three-quarter"]
BACKGROUND = (0x1E, 0x22, 0x28)


def muscle_pixels(model, pose, preset, work):
    """The muscle pixels in the last frame of a clip from rest to `pose`, seen from `preset`."""
    scene = os.path.join(work, "scene.yaml")
    with open(scene, "w") as f:
        f.write(
            "duration: 1.0\nfps: 2\nresolution: [480, 270]\nskin: opaque\n"
            f'skin_color: "#00ff00"\nmodel: {model}\ncamera: {preset}\n'
            f"poses:\n  - {{t: 0.0, pose: rest}}\n  - {{t: 0.6, pose: {pose}}}\n"
        )
    out = os.path.join(work, "frames")
    subprocess.run(["rm", "-rf", out], check=True)
    subprocess.run([BINARY, scene, "-o", out, "-q"], check=True)
    last = sorted(f for f in os.listdir(out) if f.endswith(".png"))[-1]
    img = np.asarray(Image.open(os.path.join(out, last)).convert("RGB")).astype(int)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    background = (abs(r - BACKGROUND[0]) < 12) & (abs(g - BACKGROUND[1]) < 12) & (abs(b - BACKGROUND[2]) < 12)
    return int((((r > g + 40) | (b > g + 40)) & ~background).sum())


def library_poses(model):
    """The library's poses that fit `model`, as `hand-render poses` lists them."""
    listing = subprocess.run([BINARY, "poses", "--model", model], check=True, capture_output=True, text=True)
    return [line.split("\t")[0] for line in listing.stdout.splitlines() if "does not fit" not in line]


def main():
    models = sys.argv[1].split(",") if len(sys.argv) > 1 else ["thesis", "hand25"]
    with tempfile.TemporaryDirectory() as work:
        for model in models:
            total, worst = 0, (0, "")
            named = os.path.abspath(model) if os.path.exists(model) else model
            poses = library_poses(named)
            for pose in poses:
                for preset in PRESETS:
                    n = muscle_pixels(named, pose, preset, work)
                    total += n
                    worst = max(worst, (n, f"{pose} from {preset}"))
                    if n:
                        print(f"{model} {pose} {preset}: {n}")
            print(f"{model}: {total} muscle pixels in {len(poses) * len(PRESETS)} views, worst {worst[0]} ({worst[1]})")


if __name__ == "__main__":
    main()
