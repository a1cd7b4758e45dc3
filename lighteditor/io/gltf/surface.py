"""A glTF primitive's surface beyond its base colour (io/surface.py): ``doubleSided``,
``normalTexture`` (its ``scale``) with ``TANGENT`` or tangents built from its coordinates,
``emissiveFactor`` x ``emissiveTexture`` x ``KHR_materials_emissive_strength``,
``metallicRoughnessTexture``, ``occlusionTexture`` (its ``strength``), ``COLOR_0``,
``alphaMode`` MASK (``alphaCutoff``) and BLEND with the base colour's alpha; every
texture's ``texCoord`` (0 or 1), ``KHR_texture_transform`` and sampler. What a file uses
and we do not draw is counted (``Unsupported``) and said once per feature.

The caller (gltf/mesh.py) hands in how to read an attribute and a texture's image, so this
module imports no other reader."""

from __future__ import annotations

import math

import numpy as np

from ..mesh_common import FormatError
from ..surface import Slot, Surface, sampler_bits, texture_matrix

__all__ = ["DRAWN_EXTENSIONS", "Unsupported", "check_required", "finite_number", "finite_vector", "primitive_surface",
           "texture_slot"]

# extensions whose meaning is drawn (or, for the punctual lights, read by gltf/lights.py);
# KHR_mesh_quantization only widens accessor types, which the accessor reader takes;
# EXT_mesh_gpu_instancing is read by gltf/instances.py
DRAWN_EXTENSIONS = {"KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_texture_transform",
                    "KHR_mesh_quantization", "EXT_mesh_gpu_instancing"}


def check_required(doc: dict) -> None:
    """``extensionsRequired`` that this reader cannot honour: a clear error naming them."""
    req = doc.get("extensionsRequired") or []
    missing = [e for e in req if isinstance(e, str) and e not in DRAWN_EXTENSIONS]
    if missing:
        raise FormatError(f"extensionsRequired: {', '.join(sorted(missing))} "
                          f"{'is' if len(missing) == 1 else 'are'} required to read this file, "
                          "and lighteditor does not read "
                          f"{'it' if len(missing) == 1 else 'them'}")


class Unsupported:
    """Features a file uses that are not drawn, counted per material (one note each)."""

    def __init__(self) -> None:
        self.materials: dict[str, set] = {}

    def add(self, feature: str, material) -> None:
        self.materials.setdefault(feature, set()).add(material)

    def notes(self, doc: dict | None = None) -> list[str]:
        """One line per feature; with ``doc``, also each of its ``extensionsUsed`` that is
        neither drawn nor named on a material (instancing, variants, ...)."""
        out = []
        for feature, mats in sorted(self.materials.items()):
            n = len(mats)
            out.append(f"not drawn: {feature} on {n} material{'s' if n != 1 else ''}")
        used = (doc or {}).get("extensionsUsed") or []
        for name in sorted({u for u in used if isinstance(u, str)} - DRAWN_EXTENSIONS - set(self.materials)):
            out.append(f"not drawn: {name} (the file uses it)")
        return out


def finite_number(v, default: float) -> float:
    """``v`` as a float where it is a finite JSON number, else ``default``."""
    ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
    return float(v) if ok else default


def finite_vector(v, n: int, default):
    """``v`` as a tuple of floats where it is a list of ``n`` finite numbers, else ``default``."""
    if isinstance(v, list) and len(v) == n and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v):
        return tuple(float(x) for x in v)
    return default


def texture_slot(doc: dict, info, attr, image, path: str, unsupported: Unsupported, mat_key) -> Slot | None:
    """A textureInfo as a Slot: its image, its coordinates (texCoord, transformed), its
    sampler; None where it has no readable image or coordinates."""
    if not isinstance(info, dict) or info.get("index") is None:
        return None
    coord = info.get("texCoord", 0)
    coord = coord if isinstance(coord, int) and not isinstance(coord, bool) else 0
    matrix = None
    ext = info.get("extensions") or {}
    tt = ext.get("KHR_texture_transform") if isinstance(ext, dict) else None
    if isinstance(tt, dict):
        if isinstance(tt.get("texCoord"), int) and not isinstance(tt.get("texCoord"), bool):
            coord = tt["texCoord"]
        matrix = texture_matrix(finite_vector(tt.get("offset"), 2, (0.0, 0.0)), finite_number(tt.get("rotation"), 0.0),
                                finite_vector(tt.get("scale"), 2, (1.0, 1.0)))
    uv = attr(f"TEXCOORD_{coord}")
    if uv is None or uv.shape[1] != 2 or not np.all(np.isfinite(uv)):
        return None
    tex = _texture(doc, info["index"])
    if isinstance(tex, dict):
        for e in (tex.get("extensions") or {}):
            unsupported.add(e, mat_key)                # KHR_texture_basisu, EXT_texture_webp, ...
    img = image(info["index"], path)
    if img is None:
        return None
    if matrix is not None:
        uv = uv @ matrix[:2, :2].T + matrix[:2, 2]
    return Slot(img, np.stack([uv[:, 0], 1.0 - uv[:, 1]], 1), _sampler(doc, tex))   # glTF's v points down


def primitive_surface(doc: dict, mat: dict | None, mat_key, attr, image, path: str,
                      unsupported: Unsupported) -> Surface:
    """The Surface of one primitive, in its mesh's space (gltf/instances.place turns the
    tangents with each instance). ``attr(name)``: its attribute as float64 (n, width), or
    None; ``image(texture index, path)``: that texture's RGBA pixels or None."""
    surf = Surface(double_sided=False)
    colors = attr("COLOR_0")
    if colors is not None and colors.shape[1] in (3, 4) and np.all(np.isfinite(colors)):
        surf.colors = np.clip(colors[:, :3], 0.0, 1.0)
        if colors.shape[1] == 4:
            surf.vertex_alpha = np.clip(colors[:, 3], 0.0, 1.0)
    if mat is None:
        return surf
    surf.double_sided = mat.get("doubleSided") is True
    mp = f"{path}.material"
    pbr = mat.get("pbrMetallicRoughness") or {}
    if not isinstance(pbr, dict):
        pbr = {}
    ext = mat.get("extensions") or {}
    ext = ext if isinstance(ext, dict) else {}
    for name in ext:
        if name not in DRAWN_EXTENSIONS:
            unsupported.add(name, mat_key)
    mode = mat.get("alphaMode", "OPAQUE")
    if mode in ("MASK", "BLEND"):
        surf.alpha_mode = mode
        surf.alpha_cutoff = finite_number(mat.get("alphaCutoff"), 0.5)
        raw = pbr.get("baseColorFactor")
        surf.base_alpha = min(max(finite_vector(raw, 4, (1.0, 1.0, 1.0, 1.0))[3], 0.0), 1.0)
    base_info = pbr.get("baseColorTexture")
    if isinstance(base_info, dict) and base_info.get("index") is not None:
        surf.base_sampler = _sampler(doc, _texture(doc, base_info["index"]))
    normal = mat.get("normalTexture")
    surf.normal = texture_slot(doc, normal, attr, image, f"{mp}.normalTexture", unsupported, mat_key)
    if surf.normal is not None:
        surf.normal_scale = finite_number(normal.get("scale"), 1.0)
        tangents = attr("TANGENT")
        if tangents is not None and tangents.shape[1] == 4 and np.all(np.isfinite(tangents)):
            surf.tangents = np.concatenate([tangents[:, :3], np.where(tangents[:, 3:] < 0.0, -1.0, 1.0)], axis=1)
    surf.metal_rough = texture_slot(doc, pbr.get("metallicRoughnessTexture"), attr, image,
                             f"{mp}.pbrMetallicRoughness.metallicRoughnessTexture", unsupported, mat_key)
    occ = mat.get("occlusionTexture")
    surf.occlusion = texture_slot(doc, occ, attr, image, f"{mp}.occlusionTexture", unsupported, mat_key)
    if surf.occlusion is not None:
        surf.occlusion_strength = min(max(finite_number(occ.get("strength"), 1.0), 0.0), 1.0)
    strength = 1.0
    es = ext.get("KHR_materials_emissive_strength")
    if isinstance(es, dict):
        strength = max(finite_number(es.get("emissiveStrength"), 1.0), 0.0)
    factor = finite_vector(mat.get("emissiveFactor"), 3, (0.0, 0.0, 0.0))
    surf.emissive = tuple(min(max(c, 0.0), 1.0) * strength for c in factor)
    if any(c > 0.0 for c in surf.emissive):
        surf.emissive_tex = texture_slot(doc, mat.get("emissiveTexture"), attr, image, f"{mp}.emissiveTexture",
                                  unsupported, mat_key)
    return surf


def _sampler(doc: dict, tex) -> int:
    """A texture's sampler (sampler_bits): its ``samplers`` entry, else the defaults."""
    if isinstance(tex, dict) and isinstance(tex.get("sampler"), int) and not isinstance(tex.get("sampler"), bool):
        samplers = doc.get("samplers") or []
        if 0 <= tex["sampler"] < len(samplers) and isinstance(samplers[tex["sampler"]], dict):
            s = samplers[tex["sampler"]]
            return sampler_bits(s.get("wrapS", 10497), s.get("wrapT", 10497), s.get("magFilter"))
    return 0


def _texture(doc: dict, i):
    items = doc.get("textures") or []
    return items[i] if isinstance(i, int) and not isinstance(i, bool) and 0 <= i < len(items) else None
