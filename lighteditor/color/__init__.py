"""View transforms: the picture as the user's tools show it (OpenColorIO).

``config`` finds and loads an OCIO config (OCIO's built-in CG config, ``$OCIO``, Blender's
own, or a path); ``view`` resolves a preset's ``output.view`` / ``look`` / ``display`` in it
to a processor, applied on the CPU (the reference, tests) or compiled to GLSL by OCIO for
the GPU (gpu/view_transform.py); ``neutral`` is Khronos PBR Neutral's published closed form.
The view "standard" is our own clip and sRGB encoding (reference/encode.py) and needs no
OCIO at all.

May import: nothing of ours (PyOpenColorIO, numpy); ``gpu``, ``reference``, ``io`` and
the doors above them import it."""

from .config import ConfigSource, ViewError, blender_config_path, load_config, set_user_config, user_config
from .view import STANDARD, View, ViewSpec, resolve, spec_of, view_choices

__all__ = ["STANDARD", "ConfigSource", "View", "ViewError", "ViewSpec", "blender_config_path", "load_config",
           "resolve", "set_user_config", "spec_of", "user_config", "view_choices"]
