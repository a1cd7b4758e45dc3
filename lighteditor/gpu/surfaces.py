"""A model's surfaces on the GPU (lighteditor/io/surface_table.py): the material table's two
textures, the vertex buffers of its slots' coordinates and tangents, which of
shaders/include/surface.glsl's parts a frame compiles in, and every item's draw (a model's
faces in ranges: single-sided ones with back faces culled, double-sided ones, then its
blended meshes back to front)."""

from __future__ import annotations

import moderngl
import numpy as np

from .programs import set_bytes, set_uniform

__all__ = ["TEXELS_UNIT", "bind_surface", "blended", "draw_item", "draw_sides", "surface_buffers",
           "surface_flags", "surface_textures", "vertex_kd"]

# texture units (10, 11: the shadow cache's; 3-7: lights, lists, shadows)
TEXELS_UNIT, SLOTS_UNIT, FACTORS_UNIT, FACE_ALPHA_UNIT = 8, 12, 13, 14
PER_ROW = 1024                   # material records per texture row (surface.glsl: m & 1023, m >> 10)


def surface_buffers(vao, table, n: int) -> None:
    """The per-vertex buffers of ``table`` (zeros, row 0, where None: the ground's ``n`` vertices)."""
    if table is None:
        mat = np.zeros(n, "i4")
        uv = np.zeros((n, 12), "f4")
        tangents = np.zeros((n, 4), "f4")
    else:
        mat, uv, tangents = table.mat, table.uv, table.tangents
    vao.buffer(np.ascontiguousarray(mat, dtype="i4"), "1i", ["in_mat"])
    vao.buffer(np.ascontiguousarray(uv, dtype="f4"), "4f 4f 4f", ["in_uv_a", "in_uv_b", "in_uv_c"])
    vao.buffer(np.ascontiguousarray(tangents, dtype="f4"), "4f", ["in_tangent"])


def _records(ctx: moderngl.Context, rows: np.ndarray, dtype: str) -> moderngl.Texture:
    m, k = rows.shape[0], rows.shape[1]
    per = min(m, PER_ROW)
    height = -(-m // per)
    data = np.zeros((height * per, k, 4), rows.dtype)
    data[:m] = rows
    tex = ctx.texture((per * k, height), 4, np.ascontiguousarray(data).tobytes(), dtype=dtype)
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    return tex


def surface_textures(ctx: moderngl.Context, mesh) -> tuple | None:
    """(slots RGBA32I, factors RGBA32F) of the table's material rows, and with cut-outs the
    faces' alpha for shadow rays (face_alpha)."""
    table = mesh.surface
    if table is None:
        return None
    return (_records(ctx, table.slots.astype(np.int32), "i4"),
            _records(ctx, table.factors.astype(np.float32), "f4"),
            face_alpha(ctx, mesh) if table.mask else None)


def face_alpha(ctx: moderngl.Context, mesh) -> moderngl.Texture:
    """Per face of the mesh (in its order: the face ids of the BVH), 3 RGBA32F texels:
    (uv0, uv1), (uv2, alpha0, alpha1), (alpha2, material row, 0, 0) of its corners' base
    colour coordinates and COLOR_0 alphas (shaders/include/shadows.glsl face_cut_out)."""
    table = mesh.surface
    tri = mesh.indices.reshape(-1, 3).astype(np.int64)
    uv, alpha = table.uv[:, 8:10], table.uv[:, 10]
    rec = np.zeros((len(tri), 3, 4), np.float32)
    rec[:, 0, :2], rec[:, 0, 2:] = uv[tri[:, 0]], uv[tri[:, 1]]
    rec[:, 1, :2], rec[:, 1, 2], rec[:, 1, 3] = uv[tri[:, 2]], alpha[tri[:, 0]], alpha[tri[:, 1]]
    rec[:, 2, 0], rec[:, 2, 1] = alpha[tri[:, 2]], table.mat[tri[:, 0]]
    flat = rec.reshape(-1, 4)
    rows = -(-len(flat) // 1024)
    data = np.zeros((rows * 1024, 4), np.float32)
    data[: len(flat)] = flat
    tex = ctx.texture((1024, rows), 4, data.tobytes(), dtype="f4")
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    return tex


def vertex_kd(preset, parts) -> bool:
    """Whether kd comes per fragment from the model's own colours (``material.model_colors``
    and a model some of whose meshes have a material)."""
    return bool(preset.material.model_colors and parts.mesh is not None and parts.mesh.colors is not None)


def surface_flags(preset, parts) -> tuple[int, int, int, int]:
    """(NORMAL_MAP, SURFACE_TEX, ALPHA_MASK, ALPHA_BLEND: 0) of a frame: the normal map and
    cut-outs wherever the model has them (they are geometry), the colour maps and emission
    only with the model's own colours drawn (ALPHA_BLEND is frame_setup.draw_blended's)."""
    mesh = parts.mesh
    table = None if mesh is None else mesh.surface
    if table is None:
        return 0, 0, 0, 0
    return int(table.normal_maps), int(vertex_kd(preset, parts) and table.colour_maps), int(table.mask), 0


def bind_surface(prog, preset, parts, emission: bool = True) -> None:
    """The atlas (with the model's own colours or a surface table) and the table's textures."""
    if vertex_kd(preset, parts) or parts.surface_tex is not None:
        parts.texels.use(TEXELS_UNIT)
        set_uniform(prog, "u_texels", TEXELS_UNIT)
    if parts.surface_tex is not None:
        slots, factors, alpha = parts.surface_tex
        slots.use(SLOTS_UNIT)
        factors.use(FACTORS_UNIT)
        set_uniform(prog, "u_mat_slots", SLOTS_UNIT)
        set_uniform(prog, "u_mat_factors", FACTORS_UNIT)
        set_uniform(prog, "u_emission", 1.0 if emission else 0.0)
        if alpha is not None:
            alpha.use(FACE_ALPHA_UNIT)
            set_uniform(prog, "u_face_alpha", FACE_ALPHA_UNIT)


def draw_item(prog, i: int, item, piece: int, mats, culled: bool, ranges=None) -> None:
    """Item ``i``'s draw: its piece, occluder id, id (the shadow cache's, i + 1), matrices,
    then its faces (draw_sides)."""
    if culled:
        set_uniform(prog, "u_piece", piece)
    set_uniform(prog, "u_self", item.occluder)
    set_uniform(prog, "u_item", i + 1)
    set_bytes(prog, "u_model_rel", mats[0])
    set_bytes(prog, "u_normal_matrix", mats[1])
    draw_sides(prog, item, ranges)


def draw_sides(prog, item, ranges=None) -> None:
    """A model's draw: for each range (first face, single-sided faces, faces; default its
    opaque faces, ``item.sides``) the single-sided faces with back faces culled, then the rest
    from both sides (the shader reverses the normal behind); face ids continue across the
    draws (u_face_base). Other items: one draw, as they are."""
    if item.sides is None:
        set_uniform(prog, "u_two_sided", 0)
        set_uniform(prog, "u_face_base", 0)
        item.vao.render(prog)
        return
    ctx = prog.ctx
    set_uniform(prog, "u_two_sided", 1)
    for first, single, total in ranges if ranges is not None else [(0, *item.sides)]:
        if single:
            ctx.enable(moderngl.CULL_FACE)
            ctx.cull_face = "back"
            set_uniform(prog, "u_face_base", first)
            item.vao.render(prog, vertices=3 * single, first=3 * first)
            ctx.disable(moderngl.CULL_FACE)
        if total > single:
            set_uniform(prog, "u_face_base", first + single)
            item.vao.render(prog, vertices=3 * (total - single), first=3 * (first + single))


def blended(parts) -> bool:
    """Whether the model has alphaMode BLEND meshes (drawn by frame_setup.draw_blended)."""
    return parts.mesh is not None and bool(parts.mesh.blended)
