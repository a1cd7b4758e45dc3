"""Figures of docs/interop.md: `python docs/interop/make_figures.py` writes the PNGs beside
this file and prints the table of fits and of our picture against a KHR viewer."""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests"))
from test_interop import SCENES  # noqa: E402

from lighteditor.io.photometry import falloff_curves, fit_light, spot_profile  # noqa: E402
from lighteditor.reference.khr_viewer import plane_comparison  # noqa: E402
from lighteditor.scene.lights import Attenuation, SpotLight  # noqa: E402

HERE = Path(__file__).resolve().parent


def falloff_png(light, name: str, title: str) -> None:
    c = falloff_curves(light)
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=100)
    for label, ys in c.rows:
        ax.plot(c.d, ys, lw=1, alpha=0.7, label=label)
    ax.plot(c.d, c.gltf, lw=2, label="glTF viewer after export")
    ax.plot(c.d, c.ours, lw=3, label="this light")
    ax.axhline(c.step, color="k", lw=0.8, ls="--", label="one 8-bit step (sRGB)")
    if np.isfinite(c.below_step):
        ax.axvline(c.below_step, color="grey", lw=0.8, ls=":", label=f"below one step at {c.below_step:.3g}")
    ax.set(xscale="log", yscale="log", xlabel="distance (world units)", ylabel="radiance at kd = 1",
           ylim=(c.step * 0.05, max(2.0, c.ours.max() * 1.5)), title=title)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / f"{name}.png")
    plt.close(fig)


def cone_png(light, name: str) -> None:
    ang, ours, theirs = spot_profile(light)
    fig, ax = plt.subplots(figsize=(6.4, 3.0), dpi=100)
    ax.plot(ang, ours, lw=3, label="ours (linear in cos)")
    ax.plot(ang, theirs, lw=2, label="glTF (squared)")
    for a in (light.inner_cone_deg / 2, light.outer_cone_deg / 2):
        ax.axvline(a, color="grey", lw=0.8, ls=":")
    ax.set(xlabel="angle from the axis (degrees)", ylabel="spot factor",
           title=f"spot cone {light.inner_cone_deg:g} / {light.outer_cone_deg:g} degrees (full angles)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(HERE / f"{name}.png")
    plt.close(fig)


def main() -> None:
    ogre = SpotLight(intensity=2.0, attenuation=Attenuation.ogre(32), inner_cone_deg=25, outer_cone_deg=35)
    falloff_png(ogre, "falloff_ogre32", "Ogre 32, intensity 2: ours, its neighbours, a KHR viewer after export")
    inv = SpotLight(intensity=8.0, attenuation=Attenuation(1e-4, 0, 1), range=6.0)
    falloff_png(inv, "falloff_inverse_square", "inverse square, intensity 8, range 6 (an imported light)")
    cone_png(ogre, "cone_25_35")
    print("| light | glTF intensity | range | fit rms / max (steps) | plane image max / 99 % / mean (steps) |")
    print("|---|---|---|---|---|")
    for name, (lights, _) in SCENES.items():
        f = fit_light(lights[0])
        worst, p99, mean, _ = plane_comparison(lights, (320, 180))
        rng = "—" if f.range is None else f"{f.range:g}"
        print(f"| {name} | {f.intensity:.4g} ({f.method}) | {rng} | {f.rms_steps:.1f} / {f.max_steps:.0f} | "
              f"{worst:.0f} / {p99:.0f} / {mean:.2f} |")


if __name__ == "__main__":
    main()
