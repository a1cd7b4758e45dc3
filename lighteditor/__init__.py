"""lighteditor: ambient, directional, point and spot lights over an exact forward Phong renderer.

A desktop editor (``lighteditor``), a command line (``lighteditor render``, ``check``,
``audit``, ``bench``, ``export-gltf``, ``import-gltf``, ``export-usd``, ``import-usd``) and this Python API for scripts and notebooks::

    import lighteditor as le

    preset = le.load(le.shipped_preset("three_lights"))
    preset.lights[2].position = (1.0, 2.0, 0.5)         # world units
    image = le.render(preset, size=(640, 360))           # (360, 640, 3) uint8
    le.save_png(image, "three_lights.png")
    le.save(preset, "my_three_lights.json")

Presets: load, loads, save, dumps, validate (errors are PresetError, naming the field),
shipped_preset, shipped_presets. The data are plain dataclasses: Preset (lights, camera,
material, scene, output encoding, background), AmbientLight, DirectionalLight,
PointLight, SpotLight, the lights with a size RectLight, DiskLight, SphereLight and
TubeLight, Attenuation, Material, Camera.

Images: render (uint8, the same image as ``lighteditor render``), render_linear
(float32 linear radiance), render_reference (the float64 reference), compare (max
error in 8-bit codes, PSNR), save_png. Rendering uses one headless OpenGL context, made
on first use and reused; NoContextError where none can be made. In Jupyter a Preset
shows itself as a rendered thumbnail.

Tables and conversions: OGRE_TABLE, ogre_row (distance -> coefficients), ogre_match
(coefficients -> row), kelvin_to_rgb (colour temperature), srgb_to_linear,
linear_to_srgb. glTF lights (KHR_lights_punctual): import_gltf, export_gltf. USD stages (usd-core): open_usd, import_usd, export_usd.
Which lights matter: audit (each light's visible footprint), Audit, LightFootprint.

Units and spaces: colours are linear RGB; positions are world units; directions are
world-space vectors (any non-zero length, the way the light travels); spot cones are
FULL opening angles in degrees (0 <= inner <= outer <= 180); the camera's fov_y_deg is
vertical, in degrees; attenuation is 1 / (constant + linear d + quadratic d^2) with d
in world units; images are (height, width, 3), top row first.

Only the names in ``__all__`` are public; the submodules are the implementation and may
change. Full reference with examples: docs/api.md.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = [
    "__version__",
    # presets
    "load", "loads", "save", "dumps", "validate", "PresetError", "shipped_preset", "shipped_presets",
    # the data
    "Preset", "AmbientLight", "DirectionalLight", "PointLight", "SpotLight", "RectLight", "DiskLight",
    "SphereLight", "TubeLight", "Attenuation", "Material", "Camera", "Light",
    # images
    "render", "render_linear", "render_passes", "render_reference", "compare", "save_png", "Reference", "Comparison",
    "RenderError", "NoContextError",
    # tables and conversions
    "OGRE_TABLE", "OgreRow", "ogre_row", "ogre_match", "kelvin_to_rgb", "KELVIN_MIN", "KELVIN_MAX",
    "srgb_to_linear", "linear_to_srgb",
    # glTF
    "import_gltf", "export_gltf", "open_gltf", "GltfImportWarning", "GltfError",
    # USD (usd-core: pip install 'lighteditor[usd]')
    "open_usd", "import_usd", "export_usd", "UsdImportWarning", "UsdError",
    # placing lights by their effect
    "place_light",
    # which lights matter
    "audit", "Audit", "LightFootprint",
]

# name -> the submodule that defines it, imported on first use so that ``import lighteditor``
# loads neither numpy nor moderngl (PEP 562)
_LAZY = {name: {"GltfError": "io.gltf.lights", "UsdError": "io.usd.stage"}.get(name, "api") for name in __all__[1:]}

if TYPE_CHECKING:
    from .api import (
        KELVIN_MAX,
        KELVIN_MIN,
        OGRE_TABLE,
        AmbientLight,
        Attenuation,
        Audit,
        Camera,
        Comparison,
        DirectionalLight,
        DiskLight,
        GltfImportWarning,
        Light,
        LightFootprint,
        Material,
        NoContextError,
        OgreRow,
        PointLight,
        Preset,
        PresetError,
        RectLight,
        Reference,
        RenderError,
        SphereLight,
        SpotLight,
        TubeLight,
        UsdImportWarning,
        audit,
        compare,
        dumps,
        export_gltf,
        export_usd,
        import_gltf,
        import_usd,
        kelvin_to_rgb,
        linear_to_srgb,
        load,
        loads,
        ogre_match,
        ogre_row,
        open_gltf,
        open_usd,
        place_light,
        render,
        render_linear,
        render_passes,
        render_reference,
        save,
        save_png,
        shipped_preset,
        shipped_presets,
        srgb_to_linear,
        validate,
    )
    from .io.gltf.lights import GltfError
    from .io.usd.stage import UsdError


if not TYPE_CHECKING:      # type checkers see the imports above; typos stay errors for them
    def __getattr__(name: str) -> Any:
        """Import a public name's module on its first use (keeps ``import lighteditor`` cheap)."""
        module = _LAZY.get(name)
        if module is None:
            raise AttributeError(f"module 'lighteditor' has no attribute {name!r}")
        import importlib

        value = getattr(importlib.import_module(f".{module}", __name__), name)
        globals()[name] = value          # next time without __getattr__
        return value


def __dir__() -> list[str]:
    """The public names and the module's own."""
    return sorted(set(globals()) | set(__all__))
