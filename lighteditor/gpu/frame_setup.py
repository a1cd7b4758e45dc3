"""A frame's setup that the conductor (gpu/renderer.py) and the passes beside it
(gpu/shadow_cache.py, and ``draw_blended`` here: a model's alphaMode BLEND meshes) share: the
per-piece light lists culled and uploaded, and the uniforms every draw of a frame reads."""

from __future__ import annotations

import moderngl
import numpy as np

from ..scene import camera as cam
from ..scene.lighting import contributes
from ..scene.lights import Preset
from . import shadows as shadows_mod
from .culling import cull_windowed, visible_pieces
from .geometry import SceneParts, kd_range, ks_bound
from .packing import PackedLights
from .programs import set_bytes, set_uniform
from .surfaces import bind_surface, draw_item, surface_flags, vertex_kd

__all__ = ["area_table", "bind_frame", "cull_into", "draw_blended"]


def cull_into(r, preset: Preset, packed: PackedLights, lights, budget: float) -> None:
    """Per-piece light lists (lighteditor/gpu/culling.py), uploaded as two int textures."""
    parts = r.scene_parts(preset)
    c = preset.camera
    if r.navigating:
        visible, eye = np.ones(len(parts.pieces), bool), None
    else:
        visible = visible_pieces(parts.pieces, cam.scene_view_proj(c, r._aspect, (0.0, 0.0, 0.0)))
        eye = c.position
    if r.strategy == "windowed":
        lists = cull_windowed(lights, parts.pieces)
    else:
        lists = r._culler.cull(lights, preset.material, preset.encoding, parts.pieces,
                               budget, eye=eye, visible=visible, shadows=r.shadows,
                               kd_range=kd_range(preset, parts), ks_hi=ks_bound(preset, parts),
                               exposure=2.0 ** preset.exposure_ev)
    r.lists = lists
    r.visible = visible
    p_off, p_cnt, p_idx = lists.csr("point")
    s_off, s_cnt, s_idx = lists.csr("spot")
    a_off, a_cnt, a_idx = lists.csr("area")
    table = np.stack([p_off, p_cnt, s_off + len(p_idx), s_cnt], axis=1).astype(np.int32)
    area = area_table(lists.keep_area, a_off + len(p_idx) + len(s_idx), packed.area_counts) \
        if packed.counts["area"] else None
    r._uploads.upload_lists(table, np.concatenate([p_idx, s_idx, a_idx]).astype(np.int32), area)
    r.stats.culls += 1


def area_table(keep: np.ndarray, offsets: np.ndarray, shapes) -> np.ndarray:
    """(P, 4) int32, per piece: the offset of its list of lights with a size in the index
    texture, its rect | disk << 16 and sphere | tube << 16 counts (``keep``'s columns are the
    records, sorted by shape, ``shapes`` of each: the list is sorted likewise), and how many."""
    edges = np.cumsum([0, *shapes])
    if edges[-1] != keep.shape[1]:
        raise ValueError(f"{keep.shape[1]} lights with a size on the lists, {edges[-1]} records")
    n = np.stack([keep[:, edges[k]:edges[k + 1]].sum(axis=1) for k in range(4)], axis=1)
    if n.size and n.max() > 0xFFFF:
        raise ValueError(f"{n.max()} lights of one shape on one piece: the lists hold at most 65535")
    return np.stack([offsets, n[:, 0] | (n[:, 1] << 16), n[:, 2] | (n[:, 3] << 16), n.sum(axis=1)],
                    axis=1).astype(np.int32)


def bind_frame(r, prog, preset: Preset, packed: PackedLights, parts: SceneParts, size, jitter,
               shadows: bool) -> None:
    """Set what every draw of this frame shares: material, camera, lights, lists, occluders."""
    m = preset.material
    set_uniform(prog, "u_ambient", tuple(float(x) for x in packed.ambient))
    if r.heatmap:                    # light complexity: the ambient lights count too (gpu/complexity.py)
        set_uniform(prog, "u_heat_ambient", float(sum(x.type == "ambient" and contributes(x) for x in preset.lights)))
    set_uniform(prog, "u_kd", tuple(m.diffuse))
    set_uniform(prog, "u_ks", tuple(m.specular))
    set_uniform(prog, "u_shininess", float(m.shininess))
    origin = np.asarray(parts.origin, dtype=np.float64)
    eye = np.asarray(preset.camera.position, dtype=np.float64)
    c = preset.camera
    vp_key = (c.position, c.target, c.up, c.fov_y_deg, c.near, c.far, size, parts.origin)
    if r._vp_key != vp_key:
        vp = cam.scene_view_proj(c, size[0] / size[1], origin)
        r._vp_key, r._vp_bytes = vp_key, np.ascontiguousarray(vp, dtype="f4").tobytes()
    set_bytes(prog, "u_view_proj", r._vp_bytes)
    set_uniform(prog, "u_jitter", (float(jitter[0]), float(jitter[1])))
    set_uniform(prog, "u_eye", tuple(float(v) for v in eye - origin))
    set_uniform(prog, "u_forward", tuple(float(v) for v in -cam.basis(c)[2]))
    set_uniform(prog, "u_near", float(c.near))
    r._uploads.bind_lights(prog, packed)
    if r.uses_lists(packed.counts):
        r._uploads.bind_lists(prog)
        half, n = parts.grid
        gx, gz = parts.grid_centre
        set_uniform(prog, "u_grid", (float(gx - half - origin[0]), float(gz - half - origin[2]), n / (2.0 * half),
                                     float(n)))
        set_uniform(prog, "u_grid_base", 0)
    if shadows:
        shadows_mod.bind_occluders(prog, parts)
    if parts.mesh is not None:
        bind_surface(prog, preset, parts, r.emission)


def draw_blended(renderer, preset, packed, parts, size, jitter, shadows: bool) -> None:
    """The model's blended meshes over what is drawn: after the opaque geometry, each mesh
    whole, back to front by the distance of its centre from the camera (as three.js sorts
    its transparent objects), blended over (source alpha, the target's alpha kept), depth
    tested against the opaque geometry and not written. Order-dependent where blended
    meshes overlap (docs/lighting-model.md)."""
    ctx = renderer.ctx
    model_bvh = shadows_mod.model_storage(ctx, parts) if shadows else 0
    flags = surface_flags(preset, parts)
    prog = renderer.program_for(packed.counts, shadows, model_bvh, False, False, vertex_kd(preset, parts), 0,
                                (*flags[:3], 1))
    bind_frame(renderer, prog, preset, packed, parts, size, jitter, shadows)
    eye = np.asarray(preset.camera.position, dtype=np.float64)
    order = sorted(parts.mesh.blended, key=lambda b: -float(np.linalg.norm(np.asarray(b[3]) - eye)))
    i = next(k for k, item in enumerate(parts.items) if item.sides is not None)
    fbo = ctx.fbo
    ctx.depth_func = "<"
    ctx.enable(moderngl.BLEND)
    ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA, moderngl.ZERO, moderngl.ONE)
    mask, fbo.depth_mask = fbo.depth_mask, False
    try:
        culled = renderer.uses_lists(packed.counts)
        mats = parts.matrices()[i]
        for first, count, single, _ in order:
            draw_item(prog, i, parts.items[i], parts.piece_of[i], mats, culled,
                      renderer.band_faces.ranges(renderer, parts, i, mats, [(first, single, count)]))
    finally:
        fbo.depth_mask = mask
        ctx.disable(moderngl.BLEND)
