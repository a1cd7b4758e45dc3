"""The viewport: the encoded image with the gizmo lines over it (drawn on the GPU), the
ImGuizmo translate handle of the selected light, and what a click in it selects."""

from __future__ import annotations

import copy

import moderngl
import numpy as np

from ..gpu.programs import make_program, write_matrix
from ..scene import camera as cam
from ..scene.area_lights import is_area
from ..scene.lights import PointLight, SpotLight
from .area_gizmo import handle_frame, sizes_of_frame, turn_of_frame
from .gizmos import FEW, build_lines, light_lines, pick
from .ui_scale import px

__all__ = ["GizmoDrawer", "GizmoLines", "click", "hovered_light", "translate_gizmo"]


class GizmoDrawer:
    """Draws gizmo line lists (from lighteditor.editor.gizmos) over the encoded image."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.prog = make_program(ctx, "gizmo.glsl")
        self.buf = ctx.buffer(reserve=7 * 4 * 64, dynamic=True)
        self.vao = ctx.vertex_array(self.prog, [(self.buf, "3f 4f", "in_position", "in_color")])

    def draw(self, fbo: moderngl.Framebuffer, lines: np.ndarray, view_proj: np.ndarray,
             viewport: tuple[int, int, int, int], width: float = 1.0) -> None:
        """``width``: the lines' width in pixels (the interface scale)."""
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
        write_matrix(self.prog, "u_view_proj", view_proj)
        smooth = _line_smoothing(True)         # anti-aliased lines (coverage into alpha)
        self.ctx.line_width = max(1.0, float(width))
        self.vao.render(moderngl.LINES, vertices=len(lines))
        self.ctx.line_width = 1.0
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


def with_camera(preset, camera):
    """A shallow copy of ``preset`` seen from ``camera`` (every light of the preset: gizmos
    show the lights a solo view hides, too)."""
    if camera is preset.camera:
        return preset
    out = copy.copy(preset)
    out.camera = camera
    return out


class GizmoLines:
    """The gizmos' line list, rebuilt only when the scene, the selection or the toggles
    change, and then only for the lights that changed (100 lights: ~4 ms to build whole; a
    slider or drag on one light rebuilds that light's)."""

    def __init__(self) -> None:
        self._key = None
        self._lines = None
        self._shared = None          # what every light's lines depend on
        self._each: list = []        # per light: (a copy of it, its rows)
        self.rebuilt = 0             # lights rebuilt (tests read it)

    def get(self, state, view=None) -> np.ndarray:
        """The lines of ``state``'s lights seen from ``view``'s camera (default the preset's)."""
        view = state.preset if view is None else view
        key = (state.version, state.selected, state.hovered, tuple(state.settings.gizmos.items()), view.camera)
        if key != self._key:
            self._key = key
            shown = with_camera(state.preset, view.camera)
            self._lines = self._build(shown, state.selected, state.settings.gizmos, state.hovered)
        return self._lines

    def _build(self, preset, selected, show, hovered) -> np.ndarray:
        c, m = preset.camera, preset.material
        shared = (tuple(show.items()), c.position, c.target, m.diffuse, m.specular,
                  preset.encoding, preset.view, getattr(preset, "look", ""), getattr(preset, "display", ""),
                  getattr(preset, "color_config", ""), len(preset.lights))
        if shared != self._shared:             # (the camera moving: every light anew in one batch, nothing kept)
            self._shared, self._each = shared, []
            self.rebuilt += len(preset.lights)
            return build_lines(preset, selected, show, hovered)
        each = self._each[:len(preset.lights)]
        for i, light in enumerate(preset.lights):
            marks = (i == selected, i == hovered)       # (a hover rebuilds the two lights it changes)
            if i < len(each) and each[i][2] == marks and each[i][0] == light:
                continue
            rows = light_lines(preset, i, selected, show, hovered)
            self.rebuilt += 1
            entry = (copy.deepcopy(light), rows, marks)
            if i < len(each):
                each[i] = entry
            else:
                each.append(entry)
        self._each = each
        rows = [r for _, r, _ in each if len(r)]
        return np.concatenate(rows).astype(np.float32) if rows else np.zeros((0, 7), dtype=np.float32)


def hovered_light(editor) -> int | None:
    """The light whose whole gizmo shows for the hover (editor/gizmos.py): its row in the
    light list, else its gizmo under the mouse in the viewport (only with more than
    ``FEW`` lights, where the others show their icon only)."""
    st = editor.state
    if st.hovered_row is not None:
        return st.hovered_row
    if len(st.preset.lights) <= FEW or st.settings.gizmos.get("all", False) or editor.io.want_capture_mouse:
        return None
    m = editor.io.mouse_pos
    vx, vy, w, h = editor.viewport()
    if not (vx <= m.x < vx + w and vy <= m.y < vy + h):
        return None
    view = editor.view_preset()
    shown = with_camera(st.preset, view.camera)
    return pick(shown, editor.renderer.view_proj(view, (w, h)), (w, h), m.x - vx, m.y - vy, px(14.0))


def translate_gizmo(state, imgui, rect: tuple[int, int, int, int], camera=None) -> bool:
    """ImGuizmo's translate handle on the selected point or spot light, and on a light with a
    size ImGuizmo's universal handle (move, turn and resize it: editor/area_gizmo.py) (``rect``: the
    viewport, window coordinates); a drag is one undo step. True while the handle is in use
    or under the mouse (the viewport then ignores the press). ``camera``: the viewport's
    (default the preset's)."""
    from imgui_bundle import imguizmo

    gz = imguizmo.im_guizmo
    gz.begin_frame()
    st = state
    if st.selected is None or st.selected >= len(st.preset.lights):
        return False
    light = st.preset.lights[st.selected]
    sized = is_area(light)
    if not isinstance(light, (PointLight, SpotLight)) and not sized:
        return False
    x, y, w, h = rect
    camera = st.preset.camera if camera is None else camera
    gz.set_drawlist(imgui.get_background_draw_list())
    gz.set_rect(x, y, w, h)
    view = gz.Matrix16(cam.view_relative(camera).astype(np.float32).ravel().tolist())
    proj = gz.Matrix16(cam.projection(camera, w / h).astype(np.float32).ravel().tolist())
    rel = np.asarray(light.position) - np.asarray(camera.position)
    axes = handle_frame(light) if sized else np.eye(3)        # a light with a size: resized too
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = axes, rel
    obj = gz.Matrix16([float(v) for v in m.T.reshape(-1)])
    key = f"light{st.selected}.position"
    op = gz.OPERATION.universal if sized else gz.OPERATION.translate
    if gz.manipulate(view, proj, op, gz.MODE.local if sized else gz.MODE.world, obj):
        vals = np.asarray(obj.values, dtype=np.float64).reshape(4, 4).T
        t = vals[:3, 3] + np.asarray(camera.position)
        lt = st.edit("move light", key).lights[st.selected]
        lt.position = tuple(float(x) for x in t)
        if sized:
            for field, v in sizes_of_frame(light, vals[:3, :3]).items():
                setattr(lt, field, min(max(v, 1e-4), 1e4))
            turned = turn_of_frame(light, vals[:3, :3])
            if turned is not None:
                lt.direction = turned[0]
                if light.type == "rect":
                    lt.tangent = turned[1]
    active = False
    if gz.is_using():
        st.history.hold(key)
        active = True
    return active or gz.is_over()


def click(state, view_proj: np.ndarray, rect: tuple[int, int, int, int], x: float, y: float, view=None) -> bool:
    """A left click at window (x, y) inside the viewport ``rect``: selects the light whose
    gizmo is there and returns True, else False (the press starts an orbit). ``view``: the
    preset the viewport shows (its camera; default the state's preset)."""
    vx, vy, w, h = rect
    shown = state.preset if view is None else with_camera(state.preset, view.camera)
    hit = pick(shown, view_proj, (w, h), x - vx, y - vy, px(14.0))
    if hit is None:
        return False
    state.selected = hit
    state.changed_view()
    return True
