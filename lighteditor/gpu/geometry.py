"""The scene's GPU geometry: draw items (vertex arrays, model matrices, occluder ids) and
the pieces culling works on, built once per built-in scene or model file; the model's
vertex buffers and its texel texture. Light-independent: lights live in uploads.py."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import moderngl
import numpy as np
from moderngl_window import geometry as shapes

from ..io.models import TEXEL_WIDTH
from ..scene import camera as cam
from ..scene.builtin import BUILTIN, FLOOR_ID, MODEL_ID
from ..scene.lights import Preset
from .context import RenderError
from .culling import Pieces, floor_grid
from .surfaces import surface_buffers, surface_textures, vertex_kd

__all__ = ["DrawItem", "SceneParts", "builtin_parts", "kd_range", "ks_bound", "model_parts", "model_shadow_eps",
           "scene_key", "vertex_kd"]


@dataclass
class DrawItem:
    vao: object
    model: np.ndarray
    local_lo: tuple = (-0.5, -0.5, -0.5)   # the mesh's bounds before ``model``
    local_hi: tuple = (0.5, 0.5, 0.5)
    grid: tuple | None = None               # floors: (half size, cells per side) of the patch grid
    occluder: int = -1                      # occluder id (lighteditor/scene/builtin.py) for shadows
    sphere: tuple | None = None             # impostor: (world centre, radius); the VAO is its box
    sides: tuple | None = None              # a model: (single-sided faces first, faces in all); gpu/surfaces.py

    def world_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = np.array(self.local_lo, float), np.array(self.local_hi, float)
        corners = np.array([[x, y, z, 1.0] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                            for z in (lo[2], hi[2])]) @ self.model
        return corners[:, :3].min(axis=0), corners[:, :3].max(axis=0)


@dataclass
class SceneParts:
    """A scene's draw items and its pieces for culling: the floor's grid first, then one
    piece per object. ``piece_of[i]`` is item i's piece (-1: the floor grid)."""

    items: list[DrawItem]
    pieces: Pieces
    piece_of: list[int]
    grid: tuple[float, int]
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)   # shading origin: the geometry's centre
    builtin: object = None                  # the scenes.BuiltinScene, or None for a model
    mesh: object = None                     # the model's models.Mesh (for its shadow BVH)
    shadow_tex: tuple | None = None         # the model's hierarchy (nodes, triangles, kind), built once
    model_eps: float = 0.0                  # model hits nearer than this are the surface itself
    texels: object = None                   # the model's textures (RGBA8 sRGB texels, models.TEXEL_WIDTH a row)
    surface_tex: tuple | None = None        # its material table's textures (gpu/surfaces.py)
    ground: object = None                   # scene/ground.py Ground under the model, or None
    grid_centre: tuple[float, float] = (0.0, 0.0)   # world (x, z) of the floor grid's centre
    _matrices: list | None = None

    def matrices(self) -> list[tuple[bytes, bytes]]:
        """Per item, float32 bytes of its origin-relative model and normal matrices (fixed)."""
        if self._matrices is None:
            self._matrices = [
                (np.ascontiguousarray(cam.model_relative(i.model, self.origin), dtype="f4").tobytes(),
                 np.ascontiguousarray(cam.normal_matrix(i.model), dtype="f4").tobytes())
                for i in self.items]
        return self._matrices


def scene_key(preset: Preset) -> tuple:
    """Built-in scenes by name; a model by its absolute path, modification time and
    whether a ground is under it."""
    if preset.scene != "model":
        return (preset.scene,)
    path = preset.model_path()
    if path is None:
        raise RenderError("scene.model: no model file given")
    path = path.resolve()
    try:
        mtime = path.stat().st_mtime_ns
    except OSError:
        raise RenderError(f"scene.model: {path}: no such file") from None
    return ("model", str(path), mtime, bool(preset.ground))


GROUND_CELLS = 16       # the ground's culling patches per side


def model_parts(ctx: moderngl.Context, path: Path, ground: bool = False) -> SceneParts:
    """The user's model as one draw and one piece, shaded relative to its centre; with
    ``ground``, the ground square under it (scene/ground.py) first, as a floor: drawn with
    the preset's material, its culling patches a grid, receiving the model's shadows."""
    from moderngl_window.opengl.vao import VAO

    from ..io.models import ModelError, load_mesh

    try:
        mesh = load_mesh(path)
    except ModelError as e:
        raise RenderError(f"scene.model: {e}") from None
    vao = VAO(f"model {path.name}")
    vao.buffer(np.hstack([mesh.positions, mesh.normals]).astype("f4"), "3f 3f", ["in_position", "in_normal"])
    texels = None
    if mesh.colors is not None:               # the model's own colours (drawn with VERTEX_KD)
        vao.buffer(np.hstack([mesh.colors, mesh.uvs]).astype("f4"), "3f 2f", ["in_kd", "in_uv"])
        vao.buffer(np.ascontiguousarray(mesh.tex, dtype="i4"), "4i", ["in_tex"])
        vao.buffer(np.ascontiguousarray(mesh.spec, dtype="f4"), "4f", ["in_spec"])
        texels = texel_texture(ctx, mesh.texels)
    if mesh.surface is not None:
        surface_buffers(vao, mesh.surface, len(mesh.positions))
    vao.index_buffer(mesh.indices, index_element_size=4)
    lo, hi = mesh.bounds
    rel_lo, rel_hi = lo - mesh.origin, hi - mesh.origin      # (its vertices are relative to mesh.origin)
    item = DrawItem(vao, cam.translation(mesh.origin), tuple(rel_lo), tuple(rel_hi), occluder=MODEL_ID,
                    sides=(mesh.single, mesh.opaque))
    eps = 1e-4 * (1.0 + float(np.abs(rel_lo).max()) + float(np.abs(rel_hi).max()))
    pieces = Pieces(np.array([lo - eps]), np.array([hi + eps]), np.zeros((1, 3)))
    centre = tuple(float(v) for v in 0.5 * (lo + hi))
    parts = SceneParts([item], pieces, [0], (1.0, 1), origin=centre, mesh=mesh,
                       model_eps=model_shadow_eps(lo, hi), texels=texels,
                       surface_tex=surface_textures(ctx, mesh))
    return _with_ground(parts, mesh) if ground else parts


def _with_ground(parts: SceneParts, mesh) -> SceneParts:
    """``parts`` with the ground square drawn first and its patches first among the pieces."""
    from moderngl_window.opengl.vao import VAO

    from ..scene.ground import ground_under

    g = ground_under(*mesh.bounds)
    (cx, cz), y, h = g.centre, g.y, g.half
    pos = np.array([[cx - h, y, cz - h], [cx + h, y, cz - h], [cx + h, y, cz + h], [cx - h, y, cz + h]])
    vao = VAO("ground")
    vao.buffer(np.hstack([pos - mesh.origin, np.tile([0.0, 1.0, 0.0], (4, 1))]).astype("f4"), "3f 3f",
               ["in_position", "in_normal"])             # (relative to the model's origin, as its vertices)
    if mesh.colors is not None:          # drawn by the model's program: "no material of its own"
        vao.buffer(np.zeros((4, 5), "f4"), "3f 2f", ["in_kd", "in_uv"])
        vao.buffer(np.zeros((4, 4), "i4"), "4i", ["in_tex"])          # tex.w = 0: the preset's kd
        vao.buffer(np.tile(np.array([-1.0, -1.0, -1.0, 0.0], "f4"), (4, 1)), "4f", ["in_spec"])
    if mesh.surface is not None:
        surface_buffers(vao, None, 4)                                 # row 0: no maps
    vao.index_buffer(np.array([0, 2, 1, 0, 3, 2], "u4"), index_element_size=4)
    lo, hi = np.array([cx - h, y, cz - h]) - mesh.origin, np.array([cx + h, y, cz + h]) - mesh.origin
    item = DrawItem(vao, cam.translation(mesh.origin), tuple(lo), tuple(hi), grid=(h, GROUND_CELLS),
                    occluder=FLOOR_ID)
    grid = floor_grid(h, GROUND_CELLS, y, (cx, cz))
    pieces = Pieces(np.concatenate([grid.lo, parts.pieces.lo]), np.concatenate([grid.hi, parts.pieces.hi]),
                    np.concatenate([grid.normal, parts.pieces.normal]))
    parts.items = [item, *parts.items]
    parts.pieces, parts.piece_of = pieces, [-1, len(grid)]
    parts.grid, parts.grid_centre, parts.ground = (h, GROUND_CELLS), (cx, cz), g
    return parts


def texel_texture(ctx: moderngl.Context, texels: np.ndarray | None) -> moderngl.Texture:
    """Every texture of a model in one RGBA8 texture, TEXEL_WIDTH texels a row (1 texel
    when there are none); the shader decodes sRGB and filters (shaders/include/model_kd.glsl)."""
    n = 0 if texels is None else len(texels)
    rows = max(1, -(-n // TEXEL_WIDTH))
    data = np.zeros((rows * TEXEL_WIDTH, 4), np.uint8)
    if n:
        data[:n] = texels
    tex = ctx.texture((TEXEL_WIDTH, rows), 4, data.tobytes(), dtype="f1")
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    tex.repeat_x = tex.repeat_y = False
    return tex


def kd_range(preset: Preset, parts: SceneParts) -> tuple[np.ndarray, np.ndarray] | None:
    """(smallest, largest) kd per channel where the model's own colours are drawn, else None
    (every surface takes ``material.diffuse``): what the culling bounds use."""
    if not vertex_kd(preset, parts):
        return None
    return parts.mesh.kd_bounds(preset.material.diffuse)


def ks_bound(preset: Preset, parts: SceneParts) -> np.ndarray | None:
    """The largest ks per channel where the model's own specular is drawn, else None
    (every surface takes ``material.specular``): what the culling bounds use."""
    if not vertex_kd(preset, parts):
        return None
    return parts.mesh.ks_bound(preset.material.specular)


def model_shadow_eps(lo, hi) -> float:
    """Along a model's shadow segment, hits nearer than this are the shaded surface itself
    (its neighbours through a shared edge): 1e-5 of the model's size (float32 positions
    carry about 1e-7 of it)."""
    return 1e-5 * float(np.linalg.norm(np.asarray(hi, float) - np.asarray(lo, float)) + 1e-30)


def builtin_parts(name: str) -> SceneParts:
    desc = BUILTIN[name]
    floor = shapes.quad_2d(size=(1.0, 1.0), uvs=False)
    turn = cam.rotate_x_minus_90()
    flat = ((-0.5, -0.5, 0.0), (0.5, 0.5, 0.0))
    side = 2.0 * desc.floor_half
    items = [DrawItem(floor, cam.scale((side, side, 1.0)) @ turn, *flat, grid=(desc.floor_half, desc.grid),
                      occluder=FLOOR_ID)]
    if desc.boxes or desc.spheres:
        cube = shapes.cube(size=(1.0, 1.0, 1.0), uvs=False)
        for k, box in enumerate(desc.boxes):
            items.append(DrawItem(cube, cam.scale((box.size,) * 3) @ cam.translation(box.centre),
                                  occluder=desc.box_id(k)))
        for k, sph in enumerate(desc.spheres):
            # an impostor: the sphere's bounding box, ray-cast per fragment
            d = 2.0 * sph.radius
            items.append(DrawItem(cube, cam.scale((d, d, d)) @ cam.translation(sph.centre),
                                  occluder=desc.sphere_id(k), sphere=(sph.centre, sph.radius)))
    half, n = items[0].grid
    grid = floor_grid(half, n)
    lo, hi, normal = [grid.lo], [grid.hi], [grid.normal]
    piece_of = [-1]
    for item in items[1:]:
        a, b = item.world_bounds()
        eps = 1e-4 * (1.0 + np.abs(a).max() + np.abs(b).max())
        lo.append([a - eps])
        hi.append([b + eps])
        normal.append(np.zeros((1, 3)))
        piece_of.append(len(grid) + len(piece_of) - 1)
    pieces = Pieces(np.concatenate(lo), np.concatenate(hi), np.concatenate(normal))
    return SceneParts(items, pieces, piece_of, (half, n), builtin=desc)
