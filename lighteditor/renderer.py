"""The one module that talks to moderngl: programs, buffers, targets, draw, read back.

Pipeline: a forward Phong pass writes linear radiance into an RGBA32F texture;
an encode pass clamps it, applies the output encoding and writes the target
(an RGBA8 texture for screenshots, or the window). UI and gizmos go on after.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import moderngl
import moderngl_window
import numpy as np
from moderngl_window import geometry

from . import camera as cam
from .lights import Preset
from .packing import DTYPES, PackedLights, bucket, pack
from .resources import data_dir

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


def _write(prog: moderngl.Program, name: str, matrix: np.ndarray) -> None:
    """Write a float64 matrix (pyrr layout) as float32, if the uniform is active."""
    if name in prog:
        prog[name].write(np.ascontiguousarray(matrix, dtype="f4").tobytes())


@dataclass
class DrawItem:
    vao: object
    model: np.ndarray


@dataclass
class Stats:
    """Counters that tests and benchmarks read."""

    packs: int = 0
    uploads: int = 0
    compiles: int = 0
    frames: int = 0
    program_keys: list = field(default_factory=list)


def _scene_items(name: str) -> list[DrawItem]:
    floor = geometry.quad_2d(size=(1.0, 1.0), uvs=False)
    turn = cam.rotate_x_minus_90()
    if name == "plane":
        return [DrawItem(floor, cam.scale((100.0, 100.0, 1.0)) @ turn)]
    cube = geometry.cube(size=(1.0, 1.0, 1.0), uvs=False)
    sphere = geometry.sphere(radius=1.0, sectors=64, rings=32, uvs=False)
    items = [DrawItem(floor, cam.scale((40.0, 40.0, 1.0)) @ turn)]
    for pos, size in (((-3.0, 0.75, -1.0), 1.5), ((3.5, 0.5, 1.5), 1.0), ((0.5, 1.0, -4.0), 2.0)):
        items.append(DrawItem(cube, cam.scale((size, size, size)) @ cam.translation(pos)))
    for pos, r in (((0.0, 1.0, 0.0), 1.0), ((-1.5, 0.5, 3.0), 0.5), ((4.0, 0.8, -2.5), 0.8)):
        items.append(DrawItem(sphere, cam.scale((r, r, r)) @ cam.translation(pos)))
    return items


class Renderer:
    """Draws a :class:`Preset` with moderngl. Call :meth:`mark_dirty` after edits."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.stats = Stats()
        self._programs: dict[tuple[int, int, int], moderngl.Program] = {}
        self._encode = make_program(ctx, "encode.glsl")
        self._encode_vao = ctx.vertex_array(self._encode, [])
        self._ubos = {k: ctx.buffer(reserve=16) for k in DTYPES}
        self._scenes: dict[str, list[DrawItem]] = {}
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
        key = (preset, tuple(preset.camera.position))
        if (not self._dirty and self._packed is not None and self._packed_key is not None
                and key[0] is self._packed_key[0] and key[1] == self._packed_key[1]):
            return self._packed
        packed = pack(preset.lights, preset.camera.position)
        self.stats.packs += 1
        for kind, arr in (("directional", packed.directional), ("point", packed.point),
                          ("spot", packed.spot)):
            if len(arr) > self.max_lights(kind):
                raise RenderError(
                    f"{len(arr)} {kind} lights: this GPU holds at most {self.max_lights(kind)} "
                    f"(GL_MAX_UNIFORM_BLOCK_SIZE = {self.limits['max_uniform_block_size']} bytes)")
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
        self._packed = packed
        self._packed_key = key
        self._dirty = False
        return packed

    def program_for(self, counts: dict[str, int]) -> moderngl.Program:
        key = (bucket(counts["directional"]), bucket(counts["point"]), bucket(counts["spot"]))
        prog = self._programs.get(key)
        if prog is None:
            prog = make_program(self.ctx, "phong.glsl",
                                {"DIR_CAP": key[0], "POINT_CAP": key[1], "SPOT_CAP": key[2]})
            for binding, block in enumerate(("DirBlock", "PointBlock", "SpotBlock")):
                if block in prog:
                    prog[block].binding = binding
            self._programs[key] = prog
            self.stats.compiles += 1
            self.stats.program_keys.append(key)
        return prog

    # ---- targets --------------------------------------------------------------
    def _radiance_target(self, size: tuple[int, int]):
        if self._radiance is None or self._radiance[0].size != size:
            if self._radiance is not None:
                for obj in self._radiance:
                    obj.release()
            tex = self.ctx.texture(size, 4, dtype="f4")
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            depth = self.ctx.depth_renderbuffer(size)
            fbo = self.ctx.framebuffer(color_attachments=[tex], depth_attachment=depth)
            self._radiance = (tex, depth, fbo)
        return self._radiance

    @property
    def radiance_texture(self) -> moderngl.Texture | None:
        return None if self._radiance is None else self._radiance[0]

    # ---- drawing --------------------------------------------------------------
    def view_proj(self, preset: Preset, size: tuple[int, int]) -> np.ndarray:
        return cam.view_relative(preset.camera) @ cam.projection(preset.camera, size[0] / size[1])

    def draw_radiance(self, preset: Preset, size: tuple[int, int]) -> moderngl.Texture:
        """The Phong pass into the float target; returns its texture (linear, unclamped)."""
        packed = self._update(preset)
        prog = self.program_for(packed.counts)
        tex, _, fbo = self._radiance_target(size)
        fbo.use()
        bg = preset.background
        fbo.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)
        ctx = self.ctx
        ctx.enable_only(moderngl.DEPTH_TEST)
        m = preset.material
        _set(prog, "u_ambient", tuple(float(x) for x in packed.ambient))
        _set(prog, "u_kd", tuple(m.diffuse))
        _set(prog, "u_ks", tuple(m.specular))
        _set(prog, "u_shininess", float(m.shininess))
        _write(prog, "u_view_proj", self.view_proj(preset, size))
        for binding, kind in enumerate(("directional", "point", "spot")):
            n = packed.counts[kind]
            uname = {"directional": "u_num_dir", "point": "u_num_point", "spot": "u_num_spot"}[kind]
            if n:
                prog[uname].value = n
                self._ubos[kind].bind_to_uniform_block(binding)
        for item in self.scene_items(preset.scene):
            _write(prog, "u_model_rel", cam.model_relative(item.model, preset.camera))
            _write(prog, "u_normal_matrix", cam.normal_matrix(item.model))
            item.vao.render(prog)
        self.stats.frames += 1
        return tex

    def scene_items(self, scene: str) -> list[DrawItem]:
        if scene not in self._scenes:
            self._activate()
            self._scenes[scene] = _scene_items(scene)
        return self._scenes[scene]

    def _activate(self) -> None:
        """moderngl-window's geometry creates buffers in its active context: make it ours."""
        try:
            current = moderngl_window.ctx()
        except ValueError:
            current = None
        if current is not self.ctx:
            moderngl_window.activate_context(ctx=self.ctx)

    def encode_to(self, fbo: moderngl.Framebuffer, encoding: str,
                  viewport: tuple[int, int, int, int] | None = None) -> None:
        """Encode the float target into ``fbo`` (whole, or the given viewport)."""
        tex = self._radiance[0]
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
    def render_frame(self, preset: Preset, size: tuple[int, int]) -> moderngl.Framebuffer:
        """Draw and encode into the offscreen RGBA8 target; returns it (not read back)."""
        self.draw_radiance(preset, size)
        fbo = self.offscreen_target(size)
        self.encode_to(fbo, preset.encoding)
        return fbo

    def render_image(self, preset: Preset, size: tuple[int, int]) -> np.ndarray:
        """Render offscreen; returns (H, W, 3) uint8, top row first. No UI, no gizmos."""
        return read_rgb8(self.render_frame(preset, size))

    def render_float(self, preset: Preset, size: tuple[int, int]) -> np.ndarray:
        """Linear radiance from the float32 target, (H, W, 3) float32, top row first."""
        tex = self.draw_radiance(preset, size)
        data = tex.read()
        return np.frombuffer(data, np.float32).reshape(size[1], size[0], 4)[::-1, :, :3].copy()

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
        self.vao.render(moderngl.LINES, vertices=len(lines))
        self.ctx.disable(moderngl.BLEND)
