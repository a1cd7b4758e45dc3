"""The public Python API, re-exported by the package: use it as ``import lighteditor``.

Everything here is a thin, documented layer over the package's internal modules (the
same code the command line and the editor run); only the names in ``__all__`` are
public. Heavy modules (numpy, moderngl, pygltflib) are imported on first use, so
``import lighteditor`` stays cheap.

Units and spaces, everywhere: colours are linear RGB (not sRGB; see
:func:`srgb_to_linear`), positions are world units, directions are world-space vectors
of any non-zero length (the way the light travels), cone angles are FULL opening angles
in degrees, the camera's field of view is vertical in degrees, images are (height,
width, 3) arrays with the top row first.

One module per job, this file only re-exporting them: ``presets`` (load, save, validate, the
shipped presets), ``rendering`` (images on the headless GL context), ``comparison`` (the float64
reference, compare), ``tables`` (the Ogre table, colours), ``placing`` (a light placed by its
effect), ``auditing`` (which lights matter), and the interop doors ``gltf`` and ``usd``.

May import: ``scene``, ``io``, ``gpu``, ``reference``, ``placement`` and ``footprints`` (mostly
inside functions); never ``editor``, ``bench`` or ``cli``.
"""

from __future__ import annotations

from ..footprints import Audit, LightFootprint  # which lights matter: lighteditor/footprints/
from ..scene.area_lights import DiskLight, RectLight, SphereLight, TubeLight
from ..scene.attenuation import OGRE_TABLE, OgreRow
from ..scene.colour import KELVIN_MAX, KELVIN_MIN
from ..scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    Light,
    Material,
    PointLight,
    Preset,
    SpotLight,
)
from ..scene.presets import PresetError
from .auditing import audit
from .comparison import Comparison, Reference, compare, render_reference
from .gltf import GltfImportWarning, export_gltf, import_gltf, open_gltf
from .placing import place_light
from .presets import dumps, load, loads, save, shipped_preset, shipped_presets, validate
from .rendering import NoContextError, RenderError, render, render_linear, render_passes, save_png
from .tables import kelvin_to_rgb, linear_to_srgb, ogre_match, ogre_row, srgb_to_linear
from .usd import UsdImportWarning, export_usd, import_usd, open_usd

__all__ = [
    # presets
    "load", "loads", "save", "dumps", "validate", "PresetError", "shipped_preset", "shipped_presets",
    # the data
    "Preset", "AmbientLight", "DirectionalLight", "PointLight", "SpotLight", "RectLight", "DiskLight",
    "SphereLight", "TubeLight", "Attenuation",
    "Material", "Camera", "Light",
    # images
    "render", "render_linear", "render_passes", "render_reference", "compare", "save_png", "Reference", "Comparison",
    "RenderError", "NoContextError",
    # tables and conversions
    "OGRE_TABLE", "OgreRow", "ogre_row", "ogre_match", "kelvin_to_rgb", "KELVIN_MIN", "KELVIN_MAX",
    "srgb_to_linear", "linear_to_srgb",
    # glTF
    "import_gltf", "export_gltf", "open_gltf", "GltfImportWarning",
    "import_usd", "export_usd", "open_usd", "UsdImportWarning",
    # placing lights by their effect
    "place_light",
    # which lights matter
    "audit", "Audit", "LightFootprint",
]
