"""docs/views/views.png: the shipped three_lights preset at +1.5 EV through each view of
docs/view-transforms.md (run: python docs/views/make_picture.py; Blender's config from
.ci/bpy-venv or a Blender install)."""

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

import lighteditor as le
from lighteditor.bench.views import VIEWS

preset = le.load(Path(__file__).resolve().parents[2] / "presets" / "three_lights.json")
preset.exposure_ev = 1.5
tiles = []
for view, look, config in VIEWS:
    p = preset.copy()
    p.view, p.look, p.color_config = view, look, config
    img = Image.fromarray(le.render(p, (400, 225), samples=4))
    clipped = float((np.asarray(img) >= 255).any(axis=-1).mean())
    d = ImageDraw.Draw(img)
    label = f"{view}{' / ' + look if look else ''}  (clipped {100 * clipped:.0f} %)"
    d.rectangle((0, 0, 400, 16), fill=(0, 0, 0))
    d.text((4, 2), label, fill=(255, 255, 255))
    tiles.append(img)
sheet = Image.new("RGB", (3 * 400, 2 * 225))
for k, t in enumerate(tiles):
    sheet.paste(t, ((k % 3) * 400, (k // 3) * 225))
out = Path(__file__).resolve().parent / "views.png"
sheet.save(out)
print(out)
