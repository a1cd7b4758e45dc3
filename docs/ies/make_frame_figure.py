"""docs/ies/frame.png: where an IES profile's angles lie (docs/lighting-model.md, "IES
profiles"). Left: the frame of a light pointing straight down, seen from above (+x to the
right, -z up the page): horizontal angle 0 along +x, 90 along -z, and ``ies_rotation_deg``
turning angle 0 toward 90. Right: the wall-washer profile (bilateral: it throws toward
horizontal angle 0) rendered from straight above, unturned and turned 90 degrees: its pool
moves from +x to -z, as the frame says.

Run from the repository root: python docs/ies/make_frame_figure.py"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import lighteditor as le  # noqa: E402

HERE = Path(__file__).resolve().parent


def render(rotation: float):
    wash = (HERE.parent.parent / "presets" / "ies" / "wall_washer.ies").resolve()
    p = le.Preset(scene="plane", background=(0.0, 0.0, 0.0),
                  camera=le.Camera(position=(0.0, 14.0, 0.0), target=(0.0, 0.0, 0.0), up=(0.0, 0.0, -1.0), fov_y_deg=50),
                  lights=[le.AmbientLight(color=(0.03, 0.03, 0.03)),
                          le.PointLight(position=(0.0, 1.5, 0.0), intensity=2.0, ies=str(wash), ies_rotation_deg=rotation,
                                        attenuation=le.Attenuation(1.0, 0.09, 0.032))])
    return le.render(p, (360, 360))


def main() -> None:
    fig, ax = plt.subplots(1, 3, figsize=(12, 4.2))
    a = ax[0]
    a.set_title("seen from above, light pointing down")
    a.set_xlim(-1.3, 1.3)
    a.set_ylim(-1.3, 1.3)
    a.set_aspect("equal")
    a.axis("off")
    for (dx, dy), text, colour in (((1, 0), "H = 0  (+x)", "C0"), ((0, 1), "H = 90  (-z)", "C1"),
                                   ((-1, 0), "H = 180", "0.5"), ((0, -1), "H = 270", "0.5")):
        a.annotate("", (dx, dy), (0, 0), arrowprops=dict(arrowstyle="->", color=colour, lw=2))
        a.text(1.05 * dx, 1.08 * dy + (0.05 if dy == 0 else 0), text, ha="center" if dx == 0 else
               ("left" if dx > 0 else "right"), va="bottom" if dy >= 0 else "top", color=colour)
    import math
    r = math.radians(30)
    a.annotate("", (math.cos(r), math.sin(r)), (0, 0), arrowprops=dict(arrowstyle="->", color="C2", lw=2, ls="--"))
    a.text(0.95 * math.cos(r), 0.95 * math.sin(r) + 0.08, "H = 0 with\nies_rotation_deg = 30", color="C2", fontsize=8)
    a.text(0, -1.28, "tilted: the frame turns with the light (shortest rotation from straight down)",
           ha="center", fontsize=7)
    for k, rot in enumerate((0.0, 90.0)):
        ax[k + 1].imshow(render(rot))
        ax[k + 1].set_title(f"wall washer, ies_rotation_deg = {rot:g}")
        ax[k + 1].set_xticks([0, 180, 360], ["-x", "", "+x"])
        ax[k + 1].set_yticks([0, 180, 360], ["-z", "", "+z"])
    fig.tight_layout()
    fig.savefig(HERE / "frame.png", dpi=90)


if __name__ == "__main__":
    main()
