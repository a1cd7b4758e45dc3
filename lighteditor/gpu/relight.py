"""Incremental relighting: an edit of one light costs that light, where it matters.

While the camera, the material, the scene and the image size stand still, the image is
kept as two float targets, as film relighting previewers keep a deep framebuffer (Lpics,
Pellacini et al. 2005; Lightspeed, Ragan-Kelley et al. 2007):

- **B**, the radiance of every light but the one being edited (the *active* light), with
  the deep framebuffer its pass wrote: per pixel P, N, kd (the preset's diffuse or the
  model's own colour) and the surface's ids (for shadows);
- **C** = B + the active light, the image shown.

An edit of the active light re-shades only it, from the deep framebuffer (a full-screen
triangle, shaders/relight.glsl), and only inside the scissor rectangle that covers where its
old or new contribution can matter: C = B there, plus the light. Outside, C already is B.
Nothing is ever subtracted, so nothing drifts: C is always B + one light, both shaded by the
same functions as a full pass (shaders/include/light_terms.glsl).

**The error budget is split.** B is culled with ``budget - ACTIVE_SHARE`` steps; the active
light is drawn on every piece where dropping it would cost more than ``ACTIVE_SHARE`` steps
over what B keeps there (``Culler.keep_one``). ``encode`` is concave, so the two errors add
up to at most the budget: every pixel stays within it, as in a full frame.

What each change costs (``Stats``: ``relights``, ``rebuilds``, ``full_frames``):

- the active light moved, aimed, recoloured, dimmed, re-attenuated, its cone changed, it was
  disabled or deleted (C = B), or any of these undone: one relight, inside its rectangle;
- a light added, duplicated or enabled: B takes C (a copy), the new light becomes active
  (the budget left for it is what the old active light did not use, so it may be drawn on
  more pieces); then as above;
- another light edited (switching lights): one rebuild, B without that light (about a full
  frame, the first frame of the drag) plus one relight;
- the camera, the material, the scene, the size, the budget or the shadow toggle changed, or
  several lights at once (solo, open): one full frame, as without relighting.
"""

from __future__ import annotations

import math
import weakref
from collections import Counter

import moderngl
import numpy as np

from ..scene import camera as cam
from ..scene.area_lights import drawn_with_size
from ..scene.lighting import contributes
from ..scene.lights import AmbientLight, DirectionalLight, PointLight, SpotLight
from . import shadows as shadows_mod
from .culling import Pieces
from .one_light_bounds import OneLightBounds, keep_one
from .packing import DTYPES, area_spec, casts_shadows, drawn, light_key, pack
from .uploads import LightUploads

ACTIVE_SHARE = 0.2      # steps of the budget kept for the active light
def _kind(light) -> str:
    if drawn_with_size(light):
        return "area"
    return {DirectionalLight: "directional", PointLight: "point", SpotLight: "spot"}[type(light)]


def _union(a, b):
    if a is None:
        return b
    if b is None:
        return a
    x0, y0 = min(a[0], b[0]), min(a[1], b[1])
    x1, y1 = max(a[0] + a[2], b[0] + b[2]), max(a[1] + a[3], b[1] + b[3])
    return (x0, y0, x1 - x0, y1 - y0)


def box_extents(lo: np.ndarray, hi: np.ndarray, view_proj_world: np.ndarray) -> np.ndarray:
    """Per box [lo, hi] (world), its NDC extent (x0, y0, x1, y1) in view, or NaN where it
    reaches behind the eye (then only the whole image covers it)."""
    corners = np.stack([np.stack([np.where(m & 1, hi[:, 0], lo[:, 0]), np.where(m & 2, hi[:, 1], lo[:, 1]),
                                  np.where(m & 4, hi[:, 2], lo[:, 2]), np.ones(len(lo))], axis=1)
                        for m in range(8)], axis=1)                     # (P, 8, 4)
    clip = corners @ view_proj_world
    behind = (clip[..., 3] <= 1e-9).any(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ndc = clip[..., :2] / clip[..., 3:4]
    out = np.concatenate([ndc.min(axis=1), ndc.max(axis=1)], axis=1)
    out[behind] = np.nan
    return out


def screen_rect(extents: np.ndarray, size) -> tuple | None:
    """Pixel rectangle (x, y, w, h, GL's y up) covering boxes of NDC ``extents``
    (``box_extents``), padded by a pixel; the whole image when one reaches behind the eye."""
    w, h = size
    if not len(extents):
        return None
    if np.isnan(extents).any():
        return (0, 0, w, h)
    x0 = max(0, int(math.floor((extents[:, 0].min() * 0.5 + 0.5) * w)) - 1)
    x1 = min(w, int(math.ceil((extents[:, 2].max() * 0.5 + 0.5) * w)) + 1)
    y0 = max(0, int(math.floor((extents[:, 1].min() * 0.5 + 0.5) * h)) - 1)
    y1 = min(h, int(math.ceil((extents[:, 3].max() * 0.5 + 0.5) * h)) + 1)
    if x1 <= x0 or y1 <= y0:
        return None
    return (x0, y0, x1 - x0, y1 - y0)


class Relighter:
    """Keeps B, C and the deep framebuffer for one renderer; see the module's docstring."""

    def __init__(self, renderer) -> None:
        self.r = weakref.proxy(renderer)   # the renderer owns this: no cycle keeping both alive
        self.ctx: moderngl.Context = renderer.ctx
        self._size = None
        self._targets = None
        self._programs: dict[tuple, moderngl.Program] = {}
        self._vao = None
        self._ubo = self.ctx.buffer(reserve=DTYPES["spot"].itemsize)
        self._profiles: LightUploads | None = None    # the active light's IES table
        self._context = None
        self._mode = None                  # "full": C is a full frame; "split": C = B + active
        self._active = None                # "split": (key, light) or None; B holds the others
        self._rect = None                  # where C differs from B (the active light's rectangle)
        self._spent = 0.0                  # budget steps B's dropped lights may cost
        self._kept_low = None              # per piece, B's lower bound (None: B has no lists)
        self.last_rect = None              # the scissor of the last relight (tests, bench)
        self._ambient = None
        self._vertex_kd = False
        self._index_keys = None            # per light of the last preset seen, its key
        self._cur: Counter = Counter()     # the direct lights' keys C holds
        self._keys_of = None
        self._pieces = None                # B's pieces in view, their lower bounds (self._low)
        self._visible = None

    # ---- targets ------------------------------------------------------------------------------
    def _ensure_targets(self, size) -> None:
        if self._size == size:
            return
        if self._targets is not None:
            for obj in self._targets + (self._base_only, self._fbo_b_kd):
                obj.release()
        from .passes import float_texture

        ctx = self.ctx
        base, gpos, gnormal, shown, gkd, gspec = (float_texture(ctx, size) for _ in range(6))
        depth = ctx.depth_renderbuffer(size)
        fbo_b = ctx.framebuffer(color_attachments=[base, gpos, gnormal], depth_attachment=depth)
        self._fbo_b_kd = ctx.framebuffer(color_attachments=[base, gpos, gnormal, gkd, gspec],
                                         depth_attachment=depth)
        fbo_c = ctx.framebuffer(color_attachments=[shown])
        self._base_only = ctx.framebuffer(color_attachments=[base])   # copies into B touch B alone
        self._targets = (base, gpos, gnormal, shown, depth, fbo_b, fbo_c, gkd, gspec)
        self._size = size
        self._context = None

    @property
    def shown(self) -> moderngl.Texture:
        return self._targets[3]

    # ---- the frame ------------------------------------------------------------------------------
    def _rekey(self, preset) -> None:
        """Read every light's key (O(lights)): after a full change, or without a hint."""
        keys = [light_key(x) if contributes(x) else None for x in preset.lights]
        self._index_keys, self._keys_of = keys, preset
        self._cur = Counter(k for k in keys if k is not None and k[0] != "AmbientLight")
        self._ambient = tuple(k for k in keys if k is not None and k[0] == "AmbientLight")

    def _changes(self, preset, changed) -> tuple[Counter, Counter, bool]:
        """(added, removed, ambient changed) since the last frame. With ``changed`` (the
        indices edited since then; the editor's commands know them) only those lights are
        read: O(edited), not O(lights). Updates what C holds (``_cur``) to the preset."""
        lights = preset.lights
        keys = self._index_keys
        if changed is not None and self._keys_of is preset and len(keys) == len(lights) \
                and all(0 <= i < len(lights) for i in changed):
            old, new = Counter(), Counter()
            ambient = False
            for i in changed:
                k_old, k_new = keys[i], light_key(lights[i]) if contributes(lights[i]) else None
                if k_old == k_new:
                    continue
                keys[i] = k_new
                for k, side in ((k_old, old), (k_new, new)):
                    if k is not None:
                        if k[0] == "AmbientLight":
                            ambient = True
                        else:
                            side[k] += 1
            added, removed = new - old, old - new
            self._cur.update(added)
            self._cur.subtract(removed)
            for k in removed:
                if self._cur[k] <= 0:
                    del self._cur[k]
            return added, removed, ambient
        before, ambient_before = self._cur, self._ambient
        self._rekey(preset)
        return self._cur - before, before - self._cur, self._ambient != ambient_before

    def frame(self, preset, size, changed=None) -> moderngl.Texture:
        """The image of ``preset`` (C), relighting what changed since the last frame."""
        r = self.r
        r._activate()
        self._ensure_targets(size)
        c, m = preset.camera, preset.material
        from ..color import spec_of
        from .geometry import scene_key

        context = ((c.position, c.target, c.up, c.fov_y_deg, c.near, c.far), tuple(m.diffuse), tuple(m.specular),
                   m.shininess, scene_key(preset), preset.encoding, spec_of(preset), preset.exposure_ev, tuple(preset.background), size, r.budget,
                   r.strategy, r.shadows, getattr(m, "model_colors", None))
        if context != self._context or self._index_keys is None:
            self._context = context
            self._rekey(preset)
            return self._full(preset, size)
        added, removed, ambient = self._changes(preset, changed)
        if ambient:
            return self._full(preset, size)
        if not added and not removed:
            r.stats.unchanged += 1
            return self._show(())
        if sum(added.values()) > 1:
            return self._full(preset, size)
        new = None
        if added:
            k = next(iter(added))
            keys = self._index_keys
            at = next((i for i in (changed or ()) if 0 <= i < len(keys) and keys[i] == k), None)
            new = (k, preset.lights[keys.index(k) if at is None else at])
        active_key = self._active[0] if (self._mode == "split" and self._active) else None
        if self._mode == "split" and (not removed or (sum(removed.values()) == 1 and active_key in removed)):
            if not removed and self._active is not None:        # a light added: B takes C
                self.ctx.copy_framebuffer(self._base_only, self._targets[6])
                self._spent = r.budget
                self._rect = None
            self._active = new
            self._relight(preset, size)
            return self._show(self.last_rect or ())
        if new is None:                                          # a light of B went: B again
            return self._full(preset, size)
        self._split(preset, size, new)                          # another light edited
        return self._show()

    def prime(self, preset, size, index: int) -> bool:
        """Make light ``index`` the active one now (B without it), so that its first edit is
        a relight rather than a rebuild: the editor calls this at rest for the selected light.
        The image shown stays (C is drawn again, the same within the budget). True when B was drawn."""
        light = preset.lights[index] if 0 <= index < len(preset.lights) else None
        if light is None or isinstance(light, AmbientLight) or not contributes(light):
            return False
        r = self.r
        shown = r._shown, r._shown_scale
        try:
            self.frame(preset, size)                 # up to date first (usually: nothing to do)
            key = light_key(light)
            if self._mode == "split" and self._active is not None and self._active[0] == key:
                return False
            self._split(preset, size, (key, light))
            return True
        finally:
            r.show(*shown)                           # (C drawn again: anywhere changed, if only by a hair)

    def _show(self, change=None) -> moderngl.Texture:
        """C shown; ``change``: where it changed since the last frame (Renderer.show)."""
        self.r.show(self.shown, 1.0, change)
        return self.shown

    def _full(self, preset, size) -> moderngl.Texture:
        """A whole frame, as without relighting (C holds every light)."""
        r = self.r
        r.mark_dirty()
        tex = r.draw_radiance(preset, size)
        self.ctx.copy_framebuffer(self._targets[6], r._radiance[2])
        self._mode, self._active, self._rect = "full", None, None
        r.stats.full_frames += 1
        del tex
        return self._show()

    def _split(self, preset, size, active) -> None:
        """B: every light but ``active``, culled with what the active light leaves of the
        budget, with the deep framebuffer; then C = B, and the active light relit."""
        r = self.r
        base_lights = []
        skipped = False
        for x in preset.lights:
            if not skipped and contributes(x) and not isinstance(x, AmbientLight) and light_key(x) == active[0]:
                skipped = True
                continue
            base_lights.append(x)
        budget_b = max(r.budget - ACTIVE_SHARE, 0.5 * r.budget)
        r._aspect = size[0] / size[1]
        packed = r.prepare(preset, base_lights, budget_b)
        base, _, _, _, _, fbo_b, fbo_c, _, _ = self._targets
        from .geometry import vertex_kd

        self._vertex_kd = vertex_kd(preset, r.scene_parts(preset))
        # kd per pixel only with the model's own colours (else it is the material's: less to write)
        r.draw_pass(preset, packed, size, self._fbo_b_kd if self._vertex_kd else fbo_b, base, gbuffer=True)
        self._kept_low = None if r.lists is None else r.lists.kept_low.copy()
        self._visible = None if r.visible is None else r.visible.copy()
        self._pieces = None
        self.ctx.copy_framebuffer(fbo_c, self._base_only)
        self._mode, self._active, self._rect = "split", active, None
        self._spent = budget_b
        r.stats.rebuilds += 1
        self._relight(preset, size)

    # ---- one light ------------------------------------------------------------------------------
    def _rect_of(self, preset, light, size):
        """Where ``light`` must be shaded (None: nowhere) for its dropped bound to stay
        within the budget left to it."""
        r = self.r
        if light is None:
            return None
        w, h = size
        if isinstance(light, DirectionalLight) or self._kept_low is None:
            return (0, 0, w, h)
        if self._pieces is None:    # the pieces in view, fixed while the context stands
            pieces = r.scene_parts(preset).pieces
            vis = self._visible if self._visible is not None else np.ones(len(pieces), bool)
            self._pieces = Pieces(pieces.lo[vis], pieces.hi[vis], pieces.normal[vis])
            self._low = self._kept_low[vis]
            vp = cam.scene_view_proj(preset.camera, w / h, (0.0, 0.0, 0.0))
            self._extents = box_extents(self._pieces.lo, self._pieces.hi, vp)
            from .geometry import kd_range, ks_bound

            kd = kd_range(preset, r.scene_parts(preset))
            self._bounds = OneLightBounds(self._pieces, preset.material, preset.camera.position,
                                          None if kd is None else kd[1], ks_bound(preset, r.scene_parts(preset)))
        up = self._bounds.up(light, _kind(light))
        if r.view is not None:           # a view's steps are not bounded yet: wherever the light reaches
            keep = up.max(axis=-1) > 0.0 if up.ndim > 1 else up > 0.0
        else:
            keep = keep_one(up, self._low, preset.encoding, max(0.0, r.budget - self._spent),
                            2.0 ** preset.exposure_ev)
        if not keep.any():
            return None
        return screen_rect(self._extents[keep], size)

    def _relight(self, preset, size) -> None:
        r = self.r
        light = None if self._active is None else drawn(self._active[1])    # (a profiled point light: a spot)
        rect = self._rect_of(preset, light, size)
        scissor = _union(self._rect, rect)
        self._rect = rect
        self.last_rect = scissor
        r.stats.relights += 1
        if scissor is None:
            return
        r.stats.relit_pixels += scissor[2] * scissor[3]
        parts = r.scene_parts(preset)
        kind = None if light is None else _kind(light)
        packed = pack([light], parts.origin, shadows=r.shadows) if light is not None else None
        shadows = packed is not None and casts_shadows(packed)
        built = shadows and parts.mesh is not None and parts.shadow_tex is None
        model_bvh = shadows_mod.model_storage(self.ctx, parts) if shadows else 0
        r.stats.shadow_builds += int(built)
        from .surfaces import bind_surface, surface_flags

        mask = bool(shadows and model_bvh and surface_flags(preset, parts)[2])   # cut-outs in shadow rays
        area = (packed.area_kinds, int(area_spec(preset))) if kind == "area" else (0, 1)
        prog = self._program(kind, shadows, model_bvh, self._vertex_kd, mask, 0 if packed is None else packed.ies_mode,
                             area)
        if kind == "area":
            if "u_area_counts" in prog:
                prog["u_area_counts"].value = packed.area_counts
        if packed is not None:
            arr = getattr(packed, kind)
            if shadows:
                from .packing import live_lights

                _, dirs, points, spots = live_lights([light])
                md, mp, ms = shadows_mod.occluder_masks(parts, dirs, points, spots)
                arr["color"][:, 3] = {"directional": md, "point": mp, "spot": ms}[kind]
            data = arr.tobytes()
            if self._ubo.size != len(data):
                self._ubo.orphan(len(data))
            self._ubo.write(data)
            self._ubo.bind_to_uniform_block({"directional": 0, "point": 1, "spot": 2, "area": 3}[kind])
        base, gpos, gnormal, _, _, _, fbo_c, gkd, gspec = self._targets
        origin = np.asarray(parts.origin, dtype=np.float64)
        m = preset.material

        def put(name, value):
            if name in prog:
                prog[name].value = value

        put("u_eye", tuple(float(v) for v in np.asarray(preset.camera.position, dtype=np.float64) - origin))
        put("u_kd", tuple(m.diffuse))
        put("u_ks", tuple(m.specular))
        put("u_shininess", float(m.shininess))
        base.use(0)
        gpos.use(1)
        gnormal.use(2)
        gkd.use(9)
        gspec.use(10)
        put("u_base", 0)
        put("u_gpos", 1)
        put("u_gnormal", 2)
        put("u_gkd", 9)
        put("u_gspec", 10)
        if packed is not None:
            if self._profiles is None:
                self._profiles = LightUploads(self.ctx)
            self._profiles.upload_profiles(packed.ies)
            self._profiles.bind_profiles(prog)
        if shadows:
            shadows_mod.bind_occluders(prog, parts)
        if mask:
            bind_surface(prog, preset, parts)
        ctx = self.ctx
        fbo_c.use()
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        ctx.scissor = scissor
        try:
            self._vao_for(prog).render(moderngl.TRIANGLES, vertices=3)
        finally:
            ctx.scissor = None
        self.r.clock.mark("relight")

    def _program(self, kind, shadows: bool, model_bvh: int, vertex_kd: bool, mask: bool = False,
                 ies: int = 0, area=(0, 1)) -> moderngl.Program:
        key = (kind, shadows, model_bvh, vertex_kd, mask, ies, area)
        prog = self._programs.get(key)
        if prog is None:
            from ..io.models import TEXEL_SHIFT, TEXEL_WIDTH
            from ..scene.builtin import MODEL_ID
            from .programs import TEX_SHIFT, TEX_WIDTH, make_program

            defines = {"DIR_CAP": int(kind == "directional"), "POINT_CAP": int(kind == "point"),
                       "SPOT_CAP": int(kind == "spot"), "CULLED": 0, "WINDOWED": 0, "HEATMAP": 0,
                       "SHADOWS": int(shadows), "MODEL_BVH": model_bvh, "IMPOSTOR": 0, "GBUFFER": 0,
                       "LIGHT_TEXTURES": 0, "VERTEX_KD": int(vertex_kd), "SHADOW_BITS": 0, "ID_PASS": 0, "VIS_PASS": 0, "MODEL_ID": MODEL_ID,
                       "TEX_WIDTH": TEX_WIDTH, "TEX_SHIFT": TEX_SHIFT, "NORMAL_MAP": 0, "SURFACE_TEX": 0,
                       "ALPHA_MASK": int(mask), "ALPHA_BLEND": 0, "TEXEL_WIDTH": TEXEL_WIDTH, "TEXEL_SHIFT": TEXEL_SHIFT,
                       "IES": ies, "AREA_CAP": int(kind == "area"), "AREA_KINDS": area[0], "AREA_SPEC": area[1]}
            prog = make_program(self.ctx, "relight.glsl", defines)
            for binding, block in enumerate(("DirBlock", "PointBlock", "SpotBlock", "AreaBlock")):
                if block in prog:
                    prog[block].binding = binding
            self._programs[key] = prog
            self.r.stats.compiles += 1
        return prog

    def _vao_for(self, prog):
        cache = getattr(self, "_vaos", None)
        if cache is None:
            cache = self._vaos = {}
        vao = cache.get(id(prog))
        if vao is None:
            vao = cache[id(prog)] = self.ctx.vertex_array(prog, [])
        return vao
