"""The one module that talks to moderngl: programs, buffers, targets, draw, read back.

Pipeline: a forward Phong pass writes linear radiance into an RGBA32F texture;
an encode pass clamps it, applies the output encoding and writes the target
(an RGBA8 texture for screenshots, or the window). UI and gizmos go on after.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import moderngl
import moderngl_window
import numpy as np
from moderngl_window import geometry

from . import camera as cam
from . import shadows as shadows_mod
from .culling import (DEFAULT_BUDGET, MIN_LIGHTS_TO_CULL, Culler, LightLists, Pieces, cull_windowed, floor_grid,
                      visible_pieces, window_ranges)
from .lights import Preset
from .models import TEXEL_SHIFT, TEXEL_WIDTH
from .packing import DTYPES, PackedLights, bucket, casts_shadows, pack
from .resources import data_dir
from .samples import DEFAULT_SAMPLES, MAX_SAMPLES, sample_offsets
from .scenes import BUILTIN, FLOOR_ID, MODEL_ID

STRATEGIES = ("culled", "exact", "windowed", "seed")
__all__ = ["DEFAULT_SAMPLES", "MAX_SAMPLES", "RenderError", "Renderer", "create_headless_context"]
TEX_SHIFT = 10
TEX_WIDTH = 1 << TEX_SHIFT        # row length of the light-list textures

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.M)


class RenderError(RuntimeError):
    """A scene the GPU cannot draw (too many lights, shader failure)."""


def shader_source(name: str, defines: dict[str, int] | None = None) -> str:
    """Read ``shaders/name``, resolve ``#include "..."`` and add ``#define``s after #version."""
    root = data_dir("shaders")

    def expand(path, seen: tuple[str, ...]) -> str:
        if path in seen:
            raise RenderError(f"shader include cycle: {' -> '.join(seen + (path,))}")
        text = (root / path).read_text(encoding="utf-8")
        return _INCLUDE.sub(lambda m: expand(m.group(1), seen + (path,)), text)

    src = expand(name, ())
    lines = src.split("\n", 1)
    defs = "".join(f"#define {k} {v}\n" for k, v in (defines or {}).items())
    return lines[0] + "\n" + defs + (lines[1] if len(lines) > 1 else "")


def make_program(ctx: moderngl.Context, name: str, defines: dict[str, int] | None = None):
    src = shader_source(name, defines)
    d = dict(defines or {})
    try:
        return ctx.program(
            vertex_shader=src.replace("\n", "\n#define VERTEX_SHADER 1\n", 1),
            fragment_shader=src.replace("\n", "\n#define FRAGMENT_SHADER 1\n", 1),
        )
    except moderngl.Error as e:
        raise RenderError(f"shader {name} {d} failed to compile: {e}") from None


def _set(prog: moderngl.Program, name: str, value) -> None:
    """Set a uniform the compiler may have optimised out (e.g. u_ks with no direct lights)."""
    if name in prog:
        prog[name].value = value


def _set_bytes(prog: moderngl.Program, name: str, data: bytes) -> None:
    if name in prog:
        prog[name].write(data)


def _write(prog: moderngl.Program, name: str, matrix: np.ndarray) -> None:
    """Write a float64 matrix (pyrr layout) as float32, if the uniform is active."""
    if name in prog:
        prog[name].write(np.ascontiguousarray(matrix, dtype="f4").tobytes())


@dataclass
class DrawItem:
    vao: object
    model: np.ndarray
    local_lo: tuple = (-0.5, -0.5, -0.5)   # the mesh's bounds before ``model``
    local_hi: tuple = (0.5, 0.5, 0.5)
    grid: tuple | None = None               # floors: (half size, cells per side) of the patch grid
    occluder: int = -1                      # occluder id (lighteditor/scenes.py) for shadows
    sphere: tuple | None = None             # impostor: (world centre, radius); the VAO is its box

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
    shadow_tex: tuple | None = None         # the model's BVH textures (nodes, triangles), built once
    model_eps: float = 0.0                  # model hits nearer than this are the surface itself
    texels: object = None                   # the model's textures (RGBA8 sRGB texels, models.TEXEL_WIDTH a row)
    _matrices: list | None = None

    def matrices(self) -> list[tuple[bytes, bytes]]:
        """Per item, float32 bytes of its origin-relative model and normal matrices (fixed)."""
        if self._matrices is None:
            self._matrices = [
                (np.ascontiguousarray(cam.model_relative(i.model, self.origin), dtype="f4").tobytes(),
                 np.ascontiguousarray(cam.normal_matrix(i.model), dtype="f4").tobytes())
                for i in self.items]
        return self._matrices


@dataclass
class Stats:
    """Counters that tests and benchmarks read."""

    packs: int = 0
    culls: int = 0
    uploads: int = 0
    compiles: int = 0
    frames: int = 0
    shadow_builds: int = 0
    full_frames: int = 0        # relighting: whole frames (a camera, material or scene change)
    rebuilds: int = 0           # relighting: B drawn again (another light edited)
    relights: int = 0           # relighting: the active light shaded on its own
    relit_pixels: int = 0       # relighting: pixels inside the relights' scissors
    unchanged: int = 0          # relighting: nothing that shows changed
    program_keys: list = field(default_factory=list)


def scene_key(preset: Preset) -> tuple:
    """Built-in scenes by name; a model by its absolute path and modification time."""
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
    return ("model", str(path), mtime)


def _model_parts(ctx: moderngl.Context, path: Path) -> SceneParts:
    """The user's model as one draw and one piece, shaded relative to its centre."""
    from moderngl_window.opengl.vao import VAO

    from .models import ModelError, load_mesh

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
        texels = _texel_texture(ctx, mesh.texels)
    vao.index_buffer(mesh.indices, index_element_size=4)
    lo, hi = mesh.bounds
    item = DrawItem(vao, np.eye(4), tuple(lo), tuple(hi), occluder=MODEL_ID)
    eps = 1e-4 * (1.0 + float(np.abs(lo).max()) + float(np.abs(hi).max()))
    pieces = Pieces(np.array([lo - eps]), np.array([hi + eps]), np.zeros((1, 3)))
    centre = tuple(float(v) for v in 0.5 * (lo + hi))
    return SceneParts([item], pieces, [0], (1.0, 1), origin=centre, mesh=mesh,
                      model_eps=model_shadow_eps(lo, hi), texels=texels)


def _texel_texture(ctx: moderngl.Context, texels: np.ndarray | None) -> moderngl.Texture:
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


def vertex_kd(preset: Preset, parts: SceneParts) -> bool:
    """Whether kd comes per fragment from the model's own colours (``material.model_colors``
    and a model some of whose meshes have a material)."""
    return bool(preset.material.model_colors and parts.mesh is not None and parts.mesh.colors is not None)


def kd_range(preset: Preset, parts: SceneParts) -> tuple[np.ndarray, np.ndarray] | None:
    """(smallest, largest) kd per channel where the model's own colours are drawn, else None
    (every surface takes ``material.diffuse``): what the culling bounds use."""
    if not vertex_kd(preset, parts):
        return None
    return parts.mesh.kd_bounds(preset.material.diffuse)


def model_shadow_eps(lo, hi) -> float:
    """Along a model's shadow segment, hits nearer than this are the shaded surface itself
    (its neighbours through a shared edge): 1e-5 of the model's size (float32 positions
    carry about 1e-7 of it)."""
    return 1e-5 * float(np.linalg.norm(np.asarray(hi, float) - np.asarray(lo, float)) + 1e-30)


def _scene_parts(name: str) -> SceneParts:
    desc = BUILTIN[name]
    floor = geometry.quad_2d(size=(1.0, 1.0), uvs=False)
    turn = cam.rotate_x_minus_90()
    flat = ((-0.5, -0.5, 0.0), (0.5, 0.5, 0.0))
    side = 2.0 * desc.floor_half
    items = [DrawItem(floor, cam.scale((side, side, 1.0)) @ turn, *flat, grid=(desc.floor_half, desc.grid),
                      occluder=FLOOR_ID)]
    if desc.boxes or desc.spheres:
        cube = geometry.cube(size=(1.0, 1.0, 1.0), uvs=False)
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


class Renderer:
    """Draws a :class:`Preset` with moderngl. Call :meth:`mark_dirty` after edits."""

    def __init__(self, ctx: moderngl.Context, strategy: str = "culled",
                 budget: float = DEFAULT_BUDGET) -> None:
        if strategy not in STRATEGIES:
            raise ValueError(f"strategy must be one of {', '.join(STRATEGIES)}, got {strategy!r}")
        self.ctx = ctx
        self._activate()
        self.strategy = strategy
        self.budget = budget          # culling error budget, steps of 8 bits
        self.heatmap = False          # draw the lights each piece evaluates instead of light
        self.shadows = True           # False: every light passes through geometry (the View toggle)
        self.light_textures = False   # the lights last prepared are in textures (beyond the block cap)
        self.visible: np.ndarray | None = None   # pieces in view at the last cull
        self._relighter = None
        self.lists: LightLists | None = None
        self.stats = Stats()
        self._programs: dict[tuple, moderngl.Program] = {}
        self._list_tex: dict[str, moderngl.Texture] = {}
        self._seed = None
        self._aspect = 1.0
        self._culler = Culler()
        self._heat_max = 1
        self._vp_key: tuple | None = None
        self._vp_bytes = b""
        self._encode = make_program(ctx, "encode.glsl")
        self._encode_vao = ctx.vertex_array(self._encode, [])
        self._accumulate = make_program(ctx, "accumulate.glsl")
        self._accumulate_vao = ctx.vertex_array(self._accumulate, [])
        self._accum: tuple[moderngl.Texture, moderngl.Framebuffer] | None = None
        self._shown: moderngl.Texture | None = None   # what encode_to encodes: radiance or a sum of passes
        self._shown_scale = 1.0                        # ... times this (1 / the passes summed)
        self._accumulated = 0
        self._ubos = {k: ctx.buffer(reserve=16) for k in DTYPES}
        self._scenes: dict[str, SceneParts] = {}
        self._packed: PackedLights | None = None
        self._packed_key: tuple | None = None
        self._dirty = True
        self._radiance: tuple[moderngl.Texture, moderngl.Renderbuffer, moderngl.Framebuffer] | None = None
        self.limits = {
            "max_uniform_block_size": ctx.info["GL_MAX_UNIFORM_BLOCK_SIZE"],
        }

    # ---- lights -------------------------------------------------------------
    def max_lights(self, kind: str) -> int:
        """Most lights of one type the GPU's uniform blocks hold (power-of-two capacity)."""
        n = self.limits["max_uniform_block_size"] // DTYPES[kind].itemsize
        return 1 << (n.bit_length() - 1)

    def mark_dirty(self) -> None:
        """Something in the lights or camera changed: re-pack and upload next frame."""
        self._dirty = True

    def _update(self, preset: Preset) -> PackedLights:
        # A different preset object or a moved camera re-packs by itself; edits made
        # in place to the same preset need mark_dirty().
        # the preset itself is kept (not its id, which Python reuses once it is freed)
        c = preset.camera
        key = (preset, (c.position, c.target, c.up, c.fov_y_deg, c.near, c.far), scene_key(preset),
               self.budget, self.strategy, self._aspect, self.shadows)
        if (not self._dirty and self._packed is not None and self._packed_key is not None
                and key[0] is self._packed_key[0] and key[1:] == self._packed_key[1:]):
            return self._packed
        packed = self.prepare(preset, preset.lights, self.budget)
        self._packed_key = key
        self._dirty = False
        return packed

    def prepare(self, preset: Preset, lights, budget: float) -> PackedLights:
        """Pack ``lights`` (of ``preset``'s scene), upload them and, when culling, their lists
        for ``budget``; the next pass draws them. (The relighter draws a subset this way.)"""
        origin = self.scene_parts(preset).origin
        packed = pack(lights, origin, shadows=self.shadows)
        if self.shadows and casts_shadows(packed):
            _, dirs, points, spots = _live(lights)
            md, mp, ms = shadows_mod.occluder_masks(self.scene_parts(preset), dirs, points, spots)
            packed.directional["color"][:, 3] = md
            packed.point["color"][:, 3] = mp
            packed.spot["color"][:, 3] = ms
        if self.strategy == "windowed":
            _, _, points, spots = _live(lights)
            packed.point["att"][:, 3] = np.minimum(packed.point["att"][:, 3], window_ranges(points))
            packed.spot["att"][:, 3] = np.minimum(packed.spot["att"][:, 3], window_ranges(spots))
        self.stats.packs += 1
        self.light_textures = any(packed.counts[k] > self.max_lights(k) for k in DTYPES)
        for kind, arr in (("directional", packed.directional), ("point", packed.point),
                          ("spot", packed.spot)):
            if self.light_textures:     # records one vec4 field a texel: no uniform-block cap
                self._upload_rows(f"lights_{kind}", np.ascontiguousarray(arr).view(np.float32).reshape(-1, 4),
                                  4, "f4")
                self.stats.uploads += 1
                continue
            cap = bucket(len(arr))
            if cap == 0:
                continue
            data = np.zeros(cap, DTYPES[kind])
            data[: len(arr)] = arr
            buf = self._ubos[kind]
            if buf.size != data.nbytes:
                buf.orphan(data.nbytes)
            buf.write(data.tobytes())
            self.stats.uploads += 1
        self.lists = None
        if self.uses_lists(packed.counts):
            self._cull(preset, packed, lights, budget)
        self._packed = packed
        self._packed_key = None
        return packed

    def _cull(self, preset: Preset, packed: PackedLights, lights, budget: float) -> None:
        """Per-piece light lists (lighteditor/culling.py), uploaded as two int textures."""
        parts = self.scene_parts(preset)
        c = preset.camera
        visible = visible_pieces(parts.pieces, cam.scene_view_proj(c, self._aspect, (0.0, 0.0, 0.0)))
        if self.strategy == "windowed":
            lists = cull_windowed(lights, parts.pieces)
        else:
            lists = self._culler.cull(lights, preset.material, preset.encoding, parts.pieces,
                                      budget, eye=c.position, visible=visible, shadows=self.shadows,
                                      kd_range=kd_range(preset, parts))
        self.lists = lists
        self.visible = visible
        self._heat_max = int(max(1, lists.counts().max(initial=0)))
        p_off, p_cnt, p_idx = lists.csr("point")
        s_off, s_cnt, s_idx = lists.csr("spot")
        table = np.stack([p_off, p_cnt, s_off + len(p_idx), s_cnt], axis=1).astype(np.int32)
        self._upload_rows("table", table, 4)
        self._upload_rows("index", np.concatenate([p_idx, s_idx]).astype(np.int32), 1)
        self.stats.culls += 1

    def _upload_rows(self, name: str, data: np.ndarray, components: int, dtype: str = "i4") -> None:
        """``data`` as a texture of ``components`` channels, TEX_WIDTH texels a row (int32
        light lists, or float32 light records one vec4 field a texel), kept under ``name``."""
        rows = max(1, -(-len(data) // TEX_WIDTH))
        flat = np.zeros((rows * TEX_WIDTH, components), np.dtype(dtype))
        flat[: len(data)] = data.reshape(len(data), components)
        tex = self._list_tex.get(name)
        if tex is None or tex.size != (TEX_WIDTH, rows):
            if tex is not None:
                tex.release()
            tex = self.ctx.texture((TEX_WIDTH, rows), components, dtype=dtype)
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._list_tex[name] = tex
        tex.write(flat.tobytes())

    def uses_lists(self, counts: dict[str, int]) -> bool:
        """Whether this frame evaluates per-piece light lists (culled and windowed with
        enough lights; a handful of lights is cheaper to evaluate everywhere, exactly)."""
        if self.strategy == "windowed":
            return True
        return self.strategy == "culled" and counts["point"] + counts["spot"] >= MIN_LIGHTS_TO_CULL

    def program_for(self, counts: dict[str, int], shadows: bool = False, model_bvh: bool = False,
                    impostor: bool = False, gbuffer: bool = False,
                    vertex_kd: bool = False) -> moderngl.Program:
        """The Phong program for these light counts; ``shadows`` compiles the shadow rays in
        (some light casts), ``model_bvh`` the model's hierarchy, ``impostor`` the sphere pass,
        ``gbuffer`` the deep framebuffer's outputs (relighting), ``vertex_kd`` kd from the
        model's own colours."""
        culled = self.uses_lists(counts)
        key = (bucket(counts["directional"]), bucket(counts["point"]), bucket(counts["spot"]),
               int(culled), int(self.strategy == "windowed"), int(culled and self.heatmap),
               int(shadows), int(shadows and model_bvh), int(impostor), int(gbuffer),
               int(self.light_textures), int(vertex_kd))
        prog = self._programs.get(key)
        if prog is None:
            prog = make_program(self.ctx, "phong.glsl",
                                {"DIR_CAP": key[0], "POINT_CAP": key[1], "SPOT_CAP": key[2],
                                 "CULLED": key[3], "WINDOWED": key[4], "HEATMAP": key[5],
                                 "SHADOWS": key[6], "MODEL_BVH": key[7], "IMPOSTOR": key[8],
                                 "GBUFFER": key[9], "LIGHT_TEXTURES": key[10], "VERTEX_KD": key[11],
                                 "MODEL_ID": MODEL_ID, "TEX_WIDTH": TEX_WIDTH, "TEX_SHIFT": TEX_SHIFT,
                                 "TEXEL_WIDTH": TEXEL_WIDTH, "TEXEL_SHIFT": TEXEL_SHIFT})
            for binding, block in enumerate(("DirBlock", "PointBlock", "SpotBlock")):
                if block in prog:
                    prog[block].binding = binding
            self._programs[key] = prog
            self.stats.compiles += 1
            self.stats.program_keys.append(key[:3])
        return prog

    # ---- targets --------------------------------------------------------------
    def _radiance_target(self, size: tuple[int, int]):
        if self._radiance is None or self._radiance[0].size != size:
            if self._radiance is not None:
                for obj in self._radiance:
                    obj.release()
            tex = float_texture(self.ctx, size)
            depth = self.ctx.depth_renderbuffer(size)
            fbo = self.ctx.framebuffer(color_attachments=[tex], depth_attachment=depth)
            self._radiance = (tex, depth, fbo)
        return self._radiance

    @property
    def radiance_texture(self) -> moderngl.Texture | None:
        return None if self._radiance is None else self._radiance[0]

    # ---- drawing --------------------------------------------------------------
    def view_proj(self, preset: Preset, size: tuple[int, int]) -> np.ndarray:
        """Clip-space matrix for camera-relative positions (gizmos, picking)."""
        return cam.scene_view_proj(preset.camera, size[0] / size[1], preset.camera.position)

    def draw_radiance(self, preset: Preset, size: tuple[int, int],
                      offset: tuple[float, float] = (0.0, 0.0)) -> moderngl.Texture:
        """The Phong pass into the float target; returns its texture (linear, unclamped).
        ``offset``: where in each pixel the sample lies, in pixels from its centre (x right,
        y down), for anti-aliasing; (0, 0) samples pixel centres."""
        # moderngl-window's VAOs make their vertex arrays in its active context: ours
        self._activate()
        if self.strategy == "seed":
            self._shown, self._shown_scale = self._seed_renderer().draw(preset, size), 1.0
            return self._shown
        self._aspect = size[0] / size[1]
        packed = self._update(preset)
        tex, _, fbo = self._radiance_target(size)
        return self.draw_pass(preset, packed, size, fbo, tex, offset)

    def draw_edit(self, preset: Preset, size: tuple[int, int], changed=None) -> moderngl.Texture:
        """The image after an edit, at pixel centres: with the culled and exact strategies
        through incremental relighting (lighteditor/relight.py: only the edited light is
        shaded, only where it matters), else a full pass. ``changed``: the indices of the
        lights edited since the last call, where the caller knows them (None: find out).
        Returns the linear radiance."""
        relighter = self._relighter_for(preset)
        if relighter is not None:
            return relighter.frame(preset, size, changed)
        self.mark_dirty()                 # edits are made in place
        return self.draw_radiance(preset, size)

    def prime_edit(self, preset: Preset, size: tuple[int, int], index: int) -> bool:
        """Prepare relighting for an edit of light ``index`` (draw the other lights once,
        now, not on the edit's first frame); the image shown is unchanged. True when it drew."""
        relighter = self._relighter_for(preset)
        return relighter is not None and relighter.prime(preset, size, index)

    def _relighter_for(self, preset: Preset):
        """The relighter, where relighting pays (culled or exact, no heat map, enough lights)."""
        if not (self.strategy in ("culled", "exact") and not self.heatmap and self._many_lights(preset)):
            return None
        if self._relighter is None:
            from .relight import Relighter

            self._relighter = Relighter(self)
        return self._relighter

    @staticmethod
    def _many_lights(preset: Preset) -> bool:
        """Enough point and spot lights for relighting to pay (as for culling): with fewer, a
        whole frame costs about what one light over the whole image does."""
        n = 0
        for x in preset.lights:
            if x.enabled and x.type in ("point", "spot"):
                n += 1
                if n >= MIN_LIGHTS_TO_CULL:
                    return True
        return False

    def draw_pass(self, preset: Preset, packed: PackedLights, size, fbo: moderngl.Framebuffer,
                  tex: moderngl.Texture, offset=(0.0, 0.0), gbuffer: bool = False) -> moderngl.Texture:
        """Draw the scene with the lights last prepared (``packed``) into ``fbo`` (whose first
        attachment is ``tex``); with ``gbuffer`` its next three take P, N and kd (relighting)."""
        self._activate()
        self._aspect = size[0] / size[1]
        parts = self.scene_parts(preset)
        shadows = casts_shadows(packed)
        model_bvh = shadows and parts.mesh is not None
        if model_bvh and shadows_mod.model_textures(self.ctx, parts):
            self.stats.shadow_builds += 1
        fbo.use()
        bg = preset.background
        fbo.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)
        ctx = self.ctx
        ctx.enable_only(moderngl.DEPTH_TEST)
        jitter = (-2.0 * offset[0] / size[0], 2.0 * offset[1] / size[1])
        ready: dict[bool, moderngl.Program] = {}
        culled = self.uses_lists(packed.counts)
        own = vertex_kd(preset, parts)
        for item, piece, (model_rel, normal) in zip(parts.items, parts.piece_of, parts.matrices()):
            impostor = item.sphere is not None
            prog = ready.get(impostor)
            if prog is None:
                prog = self.program_for(packed.counts, shadows, model_bvh, impostor, gbuffer, own)
                self._bind_frame(prog, preset, packed, parts, size, jitter, shadows)
                if own:
                    parts.texels.use(8)
                    _set(prog, "u_texels", 8)
                ready[impostor] = prog
                # impostors are drawn from their boxes' back faces (the camera may be inside)
                if impostor:
                    ctx.enable(moderngl.CULL_FACE)
                    ctx.cull_face = "front"
                else:
                    ctx.disable(moderngl.CULL_FACE)
            if culled:
                _set(prog, "u_piece", piece)
            _set(prog, "u_self", item.occluder)
            if impostor:
                c = np.asarray(item.sphere[0], dtype=np.float64) - np.asarray(parts.origin, dtype=np.float64)
                _set(prog, "u_sphere", (float(c[0]), float(c[1]), float(c[2]), float(item.sphere[1])))
            _set_bytes(prog, "u_model_rel", model_rel)
            _set_bytes(prog, "u_normal_matrix", normal)
            item.vao.render(prog)
        ctx.disable(moderngl.CULL_FACE)
        ctx.cull_face = "back"
        self.stats.frames += 1
        self._shown, self._shown_scale = tex, 1.0
        return tex

    def _bind_frame(self, prog, preset: Preset, packed: PackedLights, parts: SceneParts, size, jitter,
                    shadows: bool) -> None:
        """Set what every draw of this frame shares: material, camera, lights, lists, occluders."""
        m = preset.material
        _set(prog, "u_ambient", tuple(float(x) for x in packed.ambient))
        _set(prog, "u_kd", tuple(m.diffuse))
        _set(prog, "u_ks", tuple(m.specular))
        _set(prog, "u_shininess", float(m.shininess))
        origin = np.asarray(parts.origin, dtype=np.float64)
        eye = np.asarray(preset.camera.position, dtype=np.float64)
        c = preset.camera
        vp_key = (c.position, c.target, c.up, c.fov_y_deg, c.near, c.far, size, parts.origin)
        if self._vp_key != vp_key:
            vp = cam.scene_view_proj(c, size[0] / size[1], origin)
            self._vp_key, self._vp_bytes = vp_key, np.ascontiguousarray(vp, dtype="f4").tobytes()
        _set_bytes(prog, "u_view_proj", self._vp_bytes)
        _set(prog, "u_jitter", (float(jitter[0]), float(jitter[1])))
        _set(prog, "u_eye", tuple(float(v) for v in eye - origin))
        _set(prog, "u_forward", tuple(float(v) for v in -cam.basis(c)[2]))
        _set(prog, "u_near", float(c.near))
        for binding, kind in enumerate(("directional", "point", "spot")):
            n = packed.counts[kind]
            uname = {"directional": "u_num_dir", "point": "u_num_point", "spot": "u_num_spot"}[kind]
            if n:
                _set(prog, uname, n)
                if self.light_textures:
                    self._list_tex[f"lights_{kind}"].use(5 + binding)
                    _set(prog, {"directional": "u_dir_tex", "point": "u_point_tex", "spot": "u_spot_tex"}[kind],
                         5 + binding)
                else:
                    self._ubos[kind].bind_to_uniform_block(binding)
        if self.uses_lists(packed.counts):
            self._list_tex["table"].use(1)
            self._list_tex["index"].use(2)
            _set(prog, "u_table", 1)
            _set(prog, "u_index", 2)
            half, n = parts.grid
            _set(prog, "u_grid", (float(-half - origin[0]), float(-half - origin[2]), n / (2.0 * half), float(n)))
            _set(prog, "u_grid_base", 0)
            _set(prog, "u_heat_max", self._heat_max)
        if shadows:
            shadows_mod.bind_occluders(prog, parts)

    def draw_samples(self, preset: Preset, size: tuple[int, int], samples: int = 1) -> moderngl.Texture:
        """The image's linear radiance: one pass at pixel centres (unclamped) for
        ``samples`` = 1, else the mean of ``samples`` jittered passes, each clamped to
        [0, 1] first (lighteditor/samples.py has the positions)."""
        if samples <= 1:
            return self.draw_radiance(preset, size)
        for k, off in enumerate(sample_offsets(samples)):
            acc = self.accumulate(self.draw_radiance(preset, size, off), clear=k == 0)
        return acc

    def accumulate(self, tex: moderngl.Texture, clear: bool) -> moderngl.Texture:
        """Add ``clamp(tex, 0, 1)`` into the accumulation target (cleared first with
        ``clear``) and show the mean of what it holds; returns the target (its sum). The
        editor's progressive anti-aliasing adds one pass a frame this way."""
        acc_tex, acc_fbo = self._accum_target(tex.size)
        acc_fbo.use()
        if clear:
            acc_fbo.clear(0.0, 0.0, 0.0, 0.0)
            self._accumulated = 0
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        tex.use(0)
        self._accumulate["u_radiance"].value = 0
        self._accumulate_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.disable(moderngl.BLEND)
        self._accumulated += 1
        self._shown, self._shown_scale = acc_tex, 1.0 / self._accumulated
        return acc_tex

    def _accum_target(self, size: tuple[int, int]):
        if self._accum is None or self._accum[0].size != size:
            if self._accum is not None:
                for obj in self._accum:
                    obj.release()
            tex = float_texture(self.ctx, size)
            self._accum = (tex, self.ctx.framebuffer(color_attachments=[tex]))
        return self._accum

    def scene_parts(self, preset: Preset) -> SceneParts:
        """The preset's geometry and pieces, built once per scene (or model file)."""
        key = scene_key(preset)
        if key not in self._scenes:
            self._activate()
            if key[0] == "model":
                self._scenes[key] = _model_parts(self.ctx, Path(key[1]))
            else:
                self._scenes[key] = _scene_parts(key[0])
        return self._scenes[key]

    def _seed_renderer(self):
        if self._seed is None:
            self._seed = SeedRenderer(self)
        return self._seed

    def _activate(self) -> None:
        """Make our GL context current (another one in this process, a window or a second
        headless context, may have been made current since), and moderngl-window's active
        one, in which its geometry makes buffers and vertex arrays."""
        try:
            self.ctx.__enter__()
        except Exception:  # noqa: BLE001 - a window's detected context cannot always be entered
            pass
        try:
            current = moderngl_window.ctx()
        except ValueError:
            current = None
        if current is not self.ctx:
            moderngl_window.activate_context(ctx=self.ctx)

    def encode_to(self, fbo: moderngl.Framebuffer, encoding: str,
                  viewport: tuple[int, int, int, int] | None = None) -> None:
        """Encode the last image drawn (a pass or a mean of passes) into ``fbo``
        (whole, or the given viewport)."""
        tex = self._shown if self._shown is not None else self._radiance[0]
        self._encode["u_scale"].value = float(self._shown_scale)
        fbo.use()
        vp = viewport or (0, 0, tex.size[0], tex.size[1])
        fbo.viewport = vp
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        tex.use(0)
        self._encode["u_radiance"].value = 0
        self._encode["u_offset"].value = (vp[0], vp[1])
        self._encode["u_encoding"].value = 1 if encoding == "srgb" else 0
        self._encode_vao.render(moderngl.TRIANGLES, vertices=3)

    # ---- offscreen ------------------------------------------------------------
    def render_frame(self, preset: Preset, size: tuple[int, int], samples: int = 1) -> moderngl.Framebuffer:
        """Draw and encode into the offscreen RGBA8 target; returns it (not read back)."""
        self.draw_samples(preset, size, samples)
        fbo = self.offscreen_target(size)
        self.encode_to(fbo, preset.encoding)
        return fbo

    def render_image(self, preset: Preset, size: tuple[int, int], samples: int = 1) -> np.ndarray:
        """Render offscreen; returns (H, W, 3) uint8, top row first. No UI, no gizmos.
        ``samples`` > 1 anti-aliases (the mean of that many jittered passes)."""
        return read_rgb8(self.render_frame(preset, size, samples))

    def render_float(self, preset: Preset, size: tuple[int, int], samples: int = 1) -> np.ndarray:
        """Linear radiance from the float32 target, (H, W, 3) float32, top row first
        (unclamped with one sample; the mean of clamped samples with more)."""
        tex = self.draw_samples(preset, size, samples)
        data = np.frombuffer(tex.read(), np.float32).reshape(size[1], size[0], 4)[::-1, :, :3]
        return data * np.float32(self._shown_scale)

    def offscreen_target(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        cur = getattr(self, "_out", None)
        if cur is None or cur.size != size:
            if cur is not None:
                for a in cur.color_attachments:
                    a.release()
                cur.release()
            cur = self.ctx.framebuffer(color_attachments=[self.ctx.texture(size, 4)])
            self._out = cur
        return cur

    def finish(self) -> None:
        self.ctx.finish()


def _live(lights):
    from .packing import live_lights

    return live_lights(lights)


class SeedRenderer:
    """The seed course's design, kept as the baseline every figure is compared with: one
    Light struct array, one loop over every light with a branch on its type, and every
    uniform set by name, field by field, each frame. Same lighting model (exact)."""

    COMPONENTS_PER_LIGHT = 20   # int + 3 vec3 + 5 floats, each vec3 rounded up to 4

    @classmethod
    def max_lights(cls, ctx: moderngl.Context) -> int:
        """Most lights the course's uniform array holds here (power of two), from the GL limit."""
        n = max(1, (ctx.info["GL_MAX_FRAGMENT_UNIFORM_COMPONENTS"] - 64) // cls.COMPONENTS_PER_LIGHT)
        return 1 << (n.bit_length() - 1)

    def __init__(self, owner: Renderer) -> None:
        self.owner = owner
        self.ctx = owner.ctx
        self._programs: dict[int, moderngl.Program] = {}
        self._sphere = None

    def program(self, n: int) -> moderngl.Program:
        most = self.max_lights(self.ctx)
        if n > most:
            raise RenderError(f"{n} lights: the seed design holds at most {most} here "
                              f"(GL_MAX_FRAGMENT_UNIFORM_COMPONENTS = "
                              f"{self.ctx.info['GL_MAX_FRAGMENT_UNIFORM_COMPONENTS']})")
        cap = max(1, bucket(n))
        prog = self._programs.get(cap)
        if prog is None:
            prog = make_program(self.ctx, "seed.glsl", {"MAX_LIGHTS": cap})
            self._programs[cap] = prog
            self.owner.stats.compiles += 1
        return prog

    def set_uniforms(self, prog: moderngl.Program, preset: Preset) -> int:
        """Every light's every field by name, as the course's setMaterialUniforms does."""
        from .lights import AmbientLight, DirectionalLight, PointLight, SpotLight
        from .packing import cone_cosines

        lights = [x for x in preset.lights if x.enabled]
        for i, light in enumerate(lights):
            name = f"u_lights[{i}]"
            kind = {AmbientLight: 0, DirectionalLight: 1, PointLight: 2, SpotLight: 3}[type(light)]
            _set(prog, f"{name}.type", kind)
            _set(prog, f"{name}.color", tuple(float(c) * light.intensity for c in light.color))
            if isinstance(light, (PointLight, SpotLight)):
                _set(prog, f"{name}.position", tuple(float(v) for v in light.position))
                a = light.attenuation
                _set(prog, f"{name}.constant", float(a.constant))
                _set(prog, f"{name}.linear", float(a.linear))
                _set(prog, f"{name}.quadratic", float(a.quadratic))
            if isinstance(light, (DirectionalLight, SpotLight)):
                _set(prog, f"{name}.direction", tuple(float(v) for v in light.direction))
            if isinstance(light, SpotLight):
                ci, co, _ = cone_cosines(light.inner_cone_deg, light.outer_cone_deg)
                _set(prog, f"{name}.cos_inner", float(ci))
                _set(prog, f"{name}.cos_outer", float(co))
        _set(prog, "u_num_lights", len(lights))
        return len(lights)

    def draw(self, preset: Preset, size: tuple[int, int]) -> moderngl.Texture:
        owner = self.owner
        n = sum(1 for x in preset.lights if x.enabled)
        prog = self.program(n)
        self.set_uniforms(prog, preset)
        owner.stats.packs += 1
        tex, _, fbo = owner._radiance_target(size)
        fbo.use()
        bg = preset.background
        fbo.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        m = preset.material
        _set(prog, "u_kd", tuple(m.diffuse))
        _set(prog, "u_ks", tuple(m.specular))
        _set(prog, "u_shininess", float(m.shininess))
        _set(prog, "u_eye", tuple(float(v) for v in preset.camera.position))
        # the course works in world space: model matrix as is, world-to-clip view
        world_to_clip = cam.scene_view_proj(preset.camera, size[0] / size[1], (0.0, 0.0, 0.0))
        for item in owner.scene_parts(preset).items:
            vao, model = item.vao, item.model
            if item.sphere is not None:      # the course draws tessellated spheres
                if self._sphere is None:
                    self._sphere = geometry.sphere(radius=1.0, sectors=64, rings=32, uvs=False)
                vao = self._sphere
                model = cam.scale((item.sphere[1],) * 3) @ cam.translation(item.sphere[0])
            _write(prog, "u_model", model)
            _write(prog, "u_normal_matrix", cam.normal_matrix(model))
            _write(prog, "u_view_proj", world_to_clip)
            vao.render(prog)
        owner.stats.frames += 1
        return tex


def float_texture(ctx: moderngl.Context, size: tuple[int, int]) -> moderngl.Texture:
    """An RGBA32F target read texel by texel (nearest)."""
    tex = ctx.texture(size, 4, dtype="f4")
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    return tex


def read_rgb8(fbo: moderngl.Framebuffer) -> np.ndarray:
    """(H, W, 3) uint8 of an RGBA8 framebuffer, top row first."""
    w, h = fbo.size
    data = fbo.read(components=3, alignment=1)
    return np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1].copy()


def create_headless_context() -> moderngl.Context:
    """A standalone GL 3.3+ context on EGL (llvmpipe here, the GPU where there is one)."""
    try:
        return moderngl.create_standalone_context(require=330, backend="egl")
    except Exception as first:  # noqa: BLE001 - report both failures
        try:
            return moderngl.create_standalone_context(require=330)
        except Exception:  # noqa: BLE001
            raise RenderError(f"no OpenGL 3.3 context available (EGL: {first})") from None


class GizmoDrawer:
    """Draws gizmo line lists (from lighteditor.editor.gizmos) over the encoded image."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.prog = make_program(ctx, "gizmo.glsl")
        self.buf = ctx.buffer(reserve=7 * 4 * 64, dynamic=True)
        self.vao = ctx.vertex_array(self.prog, [(self.buf, "3f 4f", "in_position", "in_color")])

    def draw(self, fbo: moderngl.Framebuffer, lines: np.ndarray, view_proj: np.ndarray,
             viewport: tuple[int, int, int, int]) -> None:
        if len(lines) == 0:
            return
        data = np.ascontiguousarray(lines, dtype="f4").tobytes()
        if len(data) > self.buf.size:
            self.buf.orphan(len(data))
        self.buf.write(data)
        fbo.use()
        fbo.viewport = viewport
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        _write(self.prog, "u_view_proj", view_proj)
        smooth = _line_smoothing(True)         # anti-aliased lines (coverage into alpha)
        self.vao.render(moderngl.LINES, vertices=len(lines))
        if smooth:
            _line_smoothing(False)
        self.ctx.disable(moderngl.BLEND)


def _line_smoothing(on: bool) -> bool:
    """GL_LINE_SMOOTH (moderngl has no flag for it); False where GL refuses it."""
    try:
        from OpenGL import GL

        (GL.glEnable if on else GL.glDisable)(GL.GL_LINE_SMOOTH)
        GL.glHint(GL.GL_LINE_SMOOTH_HINT, GL.GL_NICEST)
        return True
    except Exception:  # noqa: BLE001 - no PyOpenGL or a context without it: plain lines
        return False
