"""The renderer: conducts a frame (pack and upload the lights, cull, draw the Phong pass,
accumulate samples, encode, read back), calling one module per concern.

Pipeline: a forward Phong pass writes linear radiance into an RGBA32F texture; an encode
pass clamps it, applies the output encoding and writes the target (an RGBA8 texture for
images, or the window). UI and gizmos go on after (lighteditor/editor/viewport.py).
Programs: programs.py; geometry: geometry.py; lights on the GPU: uploads.py; culling:
culling.py; shadows: shadows.py; relighting: relight.py; full-screen passes: passes.py;
counters: stats.py; per-pass timing: timing.py; relight or full frame: chooser.py; light-group passes: light_groups.py;
the seed design's baseline: seed.py.
"""

from __future__ import annotations

from pathlib import Path

import moderngl
import numpy as np

from ..io.ies.lights import attach_profiles
from ..scene import camera as cam
from ..scene.lights import Preset
from ..scene.samples import DEFAULT_SAMPLES, MAX_SAMPLES, sample_offsets
from . import shadows as shadows_mod
from .band_faces import BandFaces
from .bands import band_scissor, radiance_target
from .chooser import PathChooser, edit_frame
from .context import RenderError, activate, create_headless_context
from .culling import DEFAULT_BUDGET, Culler, LightLists, many_lights, window_ranges, worth_lists
from .direct import DirectEncode
from .frame_setup import bind_frame, cull_into, draw_blended
from .geometry import SceneParts, builtin_parts, model_parts, scene_key, vertex_kd
from .packing import PackedLights, area_spec, bucket, casts_shadows, live_lights, pack
from .passes import FullScreenPasses, read_float, read_rgb8
from .programs import phong_program, set_uniform
from .screen_cache import ScreenCache, blit
from .shadow_cache import SHADE_PASS, ShadowCache
from .stats import Stats
from .surfaces import blended, draw_item, surface_flags
from .timing import PassClock
from .uploads import LightUploads
from .view_transform import ViewStage

STRATEGIES = ("culled", "exact", "windowed", "seed")
__all__ = ["DEFAULT_SAMPLES", "MAX_SAMPLES", "STRATEGIES", "RenderError", "Renderer", "Stats",
           "create_headless_context", "read_rgb8"]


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
        self.heatmap = False          # draw how many lights each pixel evaluates instead of light (gpu/complexity.py)
        self.shadows = True           # False: every light passes through geometry (the View toggle)
        # the view is moving (frames at reduced resolution): light lists are bounded without the
        # camera (the specular peak by 1, every piece), looser but fixed, so a moving camera
        # re-culls nothing; still within the budget
        self.navigating = False
        self.region: tuple[int, int, int, int] | None = None   # a band's x, y, w, h (gpu/bands.py); None: all
        self.band_faces = BandFaces()  # ... and of a model's faces those that can reach it (gpu/band_faces.py)
        self.keep_screen = False      # a window's image kept in the screen cache even when its 8 bits are direct
        self.clipping = False         # View > Clipping: mark the pixels an 8-bit output clips (encode.glsl)
        self.emission = True          # a model's emission added (off in the light groups' passes)
        self.shadow_cache_on = True   # reuse last frame's shadow rays where nothing they depend on changed
        self._shadow_cache = ShadowCache(ctx)
        self.visible: np.ndarray | None = None   # pieces in view at the last cull
        self._relighter = None
        self.lists: LightLists | None = None
        self.stats = Stats()
        self.clock = PassClock(ctx)   # where a frame's time goes, when asked (gpu/timing.py)
        self.chooser = PathChooser()  # an edit frame: relight or draw it whole (gpu/chooser.py)
        self._programs: dict[tuple, moderngl.Program] = {}
        self._seed = None
        self._lean: moderngl.Framebuffer | None = None   # the seed's 8-bit frame last drawn by draw_edit
        self._aspect = 1.0
        self._culler = Culler()
        self._vp_key: tuple | None = None
        self._vp_bytes = b""
        self._passes = FullScreenPasses(ctx)
        self._direct = DirectEncode(ctx)   # a single-sample frame's 8 bits from its own pass
        self.screen_cache = ScreenCache(ctx)    # a window's viewport, kept for frames of the interface only
        self._views = ViewStage(ctx)       # the preset's view transform (standard: none)
        self._shown: moderngl.Texture | None = None   # what encode_to encodes: radiance or a sum of passes
        self._shown_scale = 1.0                        # ... times this (1 / the passes summed)
        self._serial, self._change = 0, None           # draws shown so far; where the last one changed it
        self._accumulated = 0
        self._uploads = LightUploads(ctx)
        self.scenes: dict[str, SceneParts] = {}   # geometry by scene key (renderers on one context may share it)
        self._packed: PackedLights | None = None
        self._packed_key: tuple | None = None
        self._dirty = True
        self._radiance: tuple[moderngl.Texture, moderngl.Renderbuffer, moderngl.Framebuffer] | None = None

    # ---- lights -------------------------------------------------------------
    def max_lights(self, kind: str) -> int:
        """Most lights of one type the GPU's uniform blocks hold (power-of-two capacity)."""
        return self._uploads.max_lights(kind)

    @property
    def light_textures(self) -> bool:
        """The lights last prepared are in textures (beyond the uniform blocks' capacity)."""
        return self._uploads.light_textures

    @property
    def view(self):
        """The view transform the last preset is drawn through (color.View; None: standard)."""
        return self._views.view

    @property
    def view_note(self) -> str:
        """Why the view the last preset asked for is drawn as standard ("" when it is not)."""
        return self._views.note

    def mark_dirty(self) -> None:
        """Something in the lights or camera changed: re-pack and upload next frame."""
        self._dirty = True

    def _update(self, preset: Preset) -> PackedLights:
        # A different preset object (kept itself: Python reuses ids) or a moved camera re-packs by itself;
        # edits in place need mark_dirty(). While navigating the lists are culled without the camera.
        self._views.use(preset)
        c = preset.camera
        view = None if self.navigating else ((c.position, c.target, c.up, c.fov_y_deg, c.near, c.far), self._aspect)
        key = (preset, view, scene_key(preset), self.budget, self.strategy, self.shadows, self.navigating,
               preset.encoding, preset.exposure_ev, self._views.view is None)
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
        attach_profiles(preset)                          # IES files named and not read yet (io/ies/lights.py)
        packed = pack(lights, origin, shadows=self.shadows)
        # the area lights' specular compiled in only where some surface has one (a model's own ks)
        packed.area_spec = area_spec(preset)
        if self.shadows and casts_shadows(packed):
            _, dirs, points, spots = live_lights(lights)
            md, mp, ms = shadows_mod.occluder_masks(self.scene_parts(preset), dirs, points, spots)
            packed.directional["color"][:, 3] = md
            packed.point["color"][:, 3] = mp
            packed.spot["color"][:, 3] = ms
        if self.strategy == "windowed":
            _, _, points, spots = live_lights(lights)
            packed.point["att"][:, 3] = np.minimum(packed.point["att"][:, 3], window_ranges(points))
            packed.spot["att"][:, 3] = np.minimum(packed.spot["att"][:, 3], window_ranges(spots))
        self.stats.packs += 1
        self.clock.mark("pack")
        self.stats.uploads += self._uploads.upload(packed)
        self.clock.mark("upload")
        self.lists = None
        if self.uses_lists(packed.counts):
            cull_into(self, preset, packed, lights, budget)      # per-piece lists (gpu/frame_setup.py)
            self.clock.mark("cull")
        self._packed = packed
        self._packed_key = None
        return packed

    def uses_lists(self, counts: dict[str, int]) -> bool:
        """Whether this frame evaluates per-piece light lists (culled and windowed with
        enough lights; a handful of lights is cheaper to evaluate everywhere, exactly)."""
        if self.strategy == "windowed":
            return True
        if self._views.view is not None:      # culling's steps are sRGB's: a view's are not bounded yet
            return False
        return self.strategy == "culled" and worth_lists(counts["point"] + counts["spot"], counts.get("area", 0))

    def program_for(self, counts: dict[str, int], shadows: bool = False, model_bvh: int = 0,
                    impostor: bool = False, gbuffer: bool = False,
                    vertex_kd: bool = False, shadow_pass: int = 0, surface=(0, 0, 0, 0),
                    encode_out: int = 0) -> moderngl.Program:
        """The Phong program for these light counts; ``shadows`` compiles the shadow rays in
        (some light casts), ``model_bvh`` the model's hierarchy (how it is stored, 0: none), ``impostor`` the sphere pass,
        ``gbuffer`` the deep framebuffer's outputs (relighting), ``vertex_kd`` kd from the
        model's own colours, ``shadow_pass`` one of the shadow cache's passes (0: none),
        ``surface`` (NORMAL_MAP, SURFACE_TEX, ALPHA_MASK, ALPHA_BLEND) the model's maps (gpu/surfaces.py),
        ``encode_out`` the 8-bit image written beside the radiance (gpu/direct.py: 1 linear, 2 sRGB)."""
        culled = self.uses_lists(counts)
        key = (bucket(counts["directional"]), bucket(counts["point"]), bucket(counts["spot"]),
               int(culled), int(self.strategy == "windowed"), int(self.heatmap),
               int(shadows), model_bvh if shadows else 0, int(impostor), int(gbuffer),
               int(self.light_textures), int(vertex_kd), shadow_pass, *surface, encode_out, self._uploads.ies_mode,
               bucket(counts.get("area", 0)), counts.get("area_kinds", 0), int(counts.get("area_spec", True)))
        prog = self._programs.get(key)
        if prog is None:
            prog = phong_program(self.ctx, key)
            self._programs[key] = prog
            self.stats.compiles += 1
            self.stats.program_keys.append(key[:3])
        return prog

    # ---- targets --------------------------------------------------------------
    def _radiance_target(self, size: tuple[int, int]):
        if self._radiance is None or self._radiance[0].size != size:
            for obj in self._radiance or ():
                obj.release()
            self._radiance = radiance_target(self, size)
        return self._radiance

    @property
    def radiance_texture(self) -> moderngl.Texture | None:
        return None if self._radiance is None else self._radiance[0]

    # ---- drawing --------------------------------------------------------------
    def view_proj(self, preset: Preset, size: tuple[int, int]) -> np.ndarray:
        """Clip-space matrix for camera-relative positions (gizmos, picking)."""
        return cam.scene_view_proj(preset.camera, size[0] / size[1], preset.camera.position)

    def draw_radiance(self, preset: Preset, size: tuple[int, int],
                      offset: tuple[float, float] = (0.0, 0.0), encode: bool = True) -> moderngl.Texture:
        """The Phong pass into the float target; returns its texture (linear, unclamped).
        ``offset``: where in each pixel the sample lies, in pixels from its centre (x right,
        y down), for anti-aliasing; (0, 0) samples pixel centres. ``encode``: the frame may be
        shown as it is (its 8 bits written by the pass itself, gpu/direct.py)."""
        # moderngl-window's VAOs make their vertex arrays in its active context: ours
        self._activate()
        if self.strategy == "seed":
            self.show(self._seed_renderer().draw(preset, size))
            return self._shown
        self._aspect = size[0] / size[1]
        packed = self._update(preset)
        tex, _, fbo = self._radiance_target(size)
        return self.draw_pass(preset, packed, size, fbo, tex, offset, cache=offset == (0.0, 0.0),
                              direct=encode and offset == (0.0, 0.0))

    def draw_edit(self, preset: Preset, size: tuple[int, int], changed=None) -> moderngl.Texture:
        """The image after an edit, at pixel centres: with the culled and exact strategies
        through incremental relighting (lighteditor/gpu/relight.py: only the edited light is
        shaded, only where it matters), else a full pass. ``changed``: the indices of the
        lights edited since the last call, where the caller knows them (None: find out;
        empty: no light, material or scene edit, only the camera may have moved).
        Returns the linear radiance."""
        # navigating, every frame has another camera: the relighter's deep framebuffer would
        # be drawn for one frame only
        if self.strategy == "seed":                # as the deck draws a frame (gpu/seed.py)
            self._lean = self._seed_renderer().draw_lean(preset, size)
            self.show(self._lean.color_attachments[0])
            return self._shown
        relighter = None if self.navigating else self._relighter_for(preset)
        if relighter is not None:                   # relight or a full frame: the cheaper (gpu/chooser.py)
            return edit_frame(self, relighter, preset, size, changed)
        if changed is None or changed:    # edits are made in place (a camera move is in _update's key)
            self.mark_dirty()
        return self.draw_radiance(preset, size)

    def prime_edit(self, preset: Preset, size: tuple[int, int], index: int) -> bool:
        """Prepare relighting for an edit of light ``index`` (draw the other lights once,
        now, not on the edit's first frame); the image shown is unchanged. True when it drew."""
        relighter = self._relighter_for(preset)
        return relighter is not None and relighter.prime(preset, size, index)

    def _relighter_for(self, preset: Preset):
        """The relighter, where relighting pays (culled or exact, no heat map, enough lights)."""
        if not (self.strategy in ("culled", "exact") and not self.heatmap and many_lights(preset.lights)) \
                or blended(self.scene_parts(preset)):             # (one surface a pixel: not under a blend)
            return None
        if self._relighter is None:
            from .relight import Relighter

            self._relighter = Relighter(self)
        return self._relighter

    def draw_pass(self, preset: Preset, packed: PackedLights, size, fbo: moderngl.Framebuffer,
                  tex: moderngl.Texture, offset=(0.0, 0.0), gbuffer: bool = False, cache: bool = False,
                  direct: bool = False) -> moderngl.Texture:
        """Draw the scene with the lights last prepared (``packed``) into ``fbo`` (whose first
        attachment is ``tex``); with ``gbuffer`` its next three take P, N and kd (relighting).
        ``cache``: whether the shadow cache may serve this pass (gpu/shadow_cache.py);
        ``direct``: the pass may write the 8-bit image too (gpu/direct.py)."""
        self._activate()
        self._aspect = size[0] / size[1]
        parts = self.scene_parts(preset)
        shadows = casts_shadows(packed)
        built = shadows and parts.mesh is not None and parts.shadow_tex is None
        model_bvh = shadows_mod.model_storage(self.ctx, parts) if shadows else 0
        self.stats.shadow_builds += int(built)
        # a model's shadows from the shadow cache's bits (gpu/shadow_cache.py): no rays here
        bits = (model_bvh and not gbuffer and cache and self.shadow_cache_on and not self.navigating
                and not self.heatmap and ShadowCache.usable(parts, packed))
        ctx = self.ctx
        if bits:
            fbo = self._shadow_cache.shading_target(self, preset, packed, parts, size, tex)
            model_bvh = 0
            self.clock.mark("shadow")
        encode_out = 0 if (bits or gbuffer or not direct or self.heatmap or blended(parts) or self._views.view) \
            else self._direct.mode(preset.encoding)
        out_scale = 2.0 ** preset.exposure_ev
        if encode_out:
            fbo = self._direct.begin(self._radiance, preset, out_scale)
        else:
            band_scissor(self, fbo)
            fbo.use()
            bg = (0.0, 0.0, 0.0) if self.heatmap else preset.background     # (heat: no lights there)
            fbo.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)   # (the bits' target has depth_mask off: its depth stays)
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "==" if bits else "<"
        jitter = (-2.0 * offset[0] / size[0], 2.0 * offset[1] / size[1])
        ready: dict[bool, moderngl.Program] = {}
        culled = self.uses_lists(packed.counts)
        own = vertex_kd(preset, parts)
        for i, (item, piece, mats) in enumerate(zip(parts.items, parts.piece_of, parts.matrices())):
            impostor = item.sphere is not None
            prog = ready.get(impostor)
            if prog is None:
                prog = self.program_for(packed.counts, shadows, model_bvh, impostor, gbuffer, own,
                                        SHADE_PASS if bits else 0, surface_flags(preset, parts), encode_out)
                if encode_out:
                    set_uniform(prog, "u_out_scale", out_scale)
                bind_frame(self, prog, preset, packed, parts, size, jitter, shadows)
                if bits:
                    self._shadow_cache.bind(prog)
                ready[impostor] = prog
                # impostors are drawn from their boxes' back faces (the camera may be inside)
                if impostor:
                    ctx.enable(moderngl.CULL_FACE)
                    ctx.cull_face = "front"
                else:
                    ctx.disable(moderngl.CULL_FACE)
            if impostor:
                c = np.asarray(item.sphere[0], dtype=np.float64) - np.asarray(parts.origin, dtype=np.float64)
                set_uniform(prog, "u_sphere", (float(c[0]), float(c[1]), float(c[2]), float(item.sphere[1])))
            draw_item(prog, i, item, piece, mats, culled, self.band_faces.ranges(self, parts, i, mats))
        if blended(parts):
            draw_blended(self, preset, packed, parts, size, jitter, shadows)
        ctx.disable(moderngl.CULL_FACE)
        ctx.cull_face = "back"
        ctx.depth_func = "<"
        band_scissor(self, fbo, on=False)
        self.stats.frames += 1
        self.show(tex)
        if encode_out:
            self._direct.made(tex, self._serial, out_scale, preset.encoding)
        self.clock.mark("phong")
        return tex

    def draw_items(self, prog, parts: SceneParts, culled: bool) -> None:
        """Every item of ``parts`` with ``prog`` (no impostors: the shadow cache's passes)."""
        self.ctx.disable(moderngl.CULL_FACE)
        for i, (item, piece, mats) in enumerate(zip(parts.items, parts.piece_of, parts.matrices())):
            draw_item(prog, i, item, piece, mats, culled, self.band_faces.ranges(self, parts, i, mats))

    def draw_samples(self, preset: Preset, size: tuple[int, int], samples: int = 1,
                     clamp: bool = True) -> moderngl.Texture:
        """The image's linear radiance: one pass at pixel centres (unclamped) for
        ``samples`` = 1, else the mean of ``samples`` jittered passes, each clamped first
        to where its 8-bit value clips, [0, 2^-exposure_ev] (unclamped without ``clamp``:
        linear HDR output); lighteditor/scene/samples.py has the positions."""
        if samples <= 1:
            return self.draw_radiance(preset, size)
        self._activate()
        self._views.use(preset)
        limit = 2.0 ** -preset.exposure_ev if clamp and self._views.view is None else 3.0e38
        for k, off in enumerate(sample_offsets(samples)):
            acc = self.accumulate(self.draw_radiance(preset, size, off, encode=False), clear=k == 0, clamp_max=limit)
        return acc

    def accumulate(self, tex: moderngl.Texture, clear: bool, clamp_max: float = 1.0) -> moderngl.Texture:
        """Add ``clamp(tex, 0, clamp_max)`` into the accumulation target (cleared first
        with ``clear``) and show the mean of what it holds; returns the target (its sum).
        The editor's progressive anti-aliasing adds one pass a frame this way."""
        acc_tex = self._passes.accumulate(tex, clear, clamp_max)
        self._accumulated = 1 if clear else self._accumulated + 1
        self.show(acc_tex, 1.0 / self._accumulated)
        self.clock.mark("aa")
        return acc_tex

    def scene_parts(self, preset: Preset) -> SceneParts:
        """The preset's geometry and pieces, built once per scene (or model file)."""
        key = scene_key(preset)
        if key not in self.scenes:
            self._activate()
            if key[0] == "model":
                self.scenes[key] = model_parts(self.ctx, Path(key[1]), ground=key[3])
            else:
                self.scenes[key] = builtin_parts(key[0])
        return self.scenes[key]

    def _seed_renderer(self):
        if self._seed is None:
            from .seed import SeedRenderer

            self._seed = SeedRenderer(self)
        return self._seed

    def _activate(self) -> None:
        """Make our GL context current, and moderngl-window's active one (context.activate)."""
        activate(self.ctx)

    def encode_to(self, fbo: moderngl.Framebuffer, encoding: str,
                  viewport: tuple[int, int, int, int] | None = None, exposure_ev: float = 0.0) -> None:
        """Encode the last image drawn (a pass or a mean of passes), times 2^``exposure_ev``,
        into ``fbo`` (whole, or the given viewport); ``clipping`` marks what clips."""
        self._activate()            # a view's encode program is compiled here, in our context
        if self._lean is not None and self._shown is self._lean.color_attachments[0] \
                and blit(self._lean, fbo, viewport or (0, 0, *self._lean.size)):
            return                                 # the lean seed's frame: 8 bits already
        tex, scale, views, key = self._request(fbo, encoding, viewport, exposure_ev)
        owned = fbo is self._passes.owned_target
        rect = self._direct.change_since(key, self._serial, self._change, owned)
        vp = tuple(viewport or (0, 0, *tex.size))
        if not owned and self.screen_cache.serve((key, self._serial), fbo, vp):
            pass                                   # a window's frame that redraws only its interface
        elif not owned and self.screen_cache.patchable(key, self._serial, self._change, tex.size):
            # a window's frame after a relit light: only where it changed, into the kept 8 bits
            self.screen_cache.patch(lambda target, rect: self._passes.encode(
                tex, scale, target, encoding, (0, 0, *vp[2:]), self.clipping, rect, view=views),
                (key, self._serial), self._change, fbo, vp)
        elif rect is None and (owned or not self.keep_screen) and self._direct.serve(
                tex, self._serial, scale, encoding, fbo, viewport, self.clipping, self._passes):
            pass                                   # the pass's own 8 bits (enlarged while moving)
        elif rect is None:
            # a window's viewport is kept (gpu/screen_cache.py; while the exact frame comes in bands,
            # its rows are revealed there: editor/rest_bands.py)
            target, tvp = (fbo, viewport) if owned else (self.screen_cache.target(vp[2:]), (0, 0, *vp[2:]))
            if not self._direct.serve(tex, self._serial, scale, encoding, target, tvp, self.clipping, self._passes):
                self._passes.encode(tex, scale, target, encoding, tvp or vp, self.clipping, view=views)
            if not owned and not self.screen_cache.kept((key, self._serial), fbo, vp):
                self._passes.encode(tex, scale, fbo, encoding, viewport, self.clipping, view=views)
        elif rect:                                 # only where the last frame changed (a relit light)
            self._passes.encode(tex, scale, fbo, encoding, viewport, self.clipping, rect, view=views)
        self._direct.encoded(key, self._serial)
        self.clock.mark("encode")

    def _request(self, fbo, encoding: str, viewport, exposure_ev: float):
        """What encode_to draws: (image, its scale, the view's textures, the request's key)."""
        tex = self._shown if self._shown is not None else self._radiance[0]
        scale, views = self._shown_scale * 2.0 ** exposure_ev, self._views.textures
        return tex, scale, views, (fbo, tex, (scale, encoding, tuple(viewport or (0, 0, *tex.size)), self.clipping,
                                              None if views is None else views.view.key))

    def reveal(self, tex: moderngl.Texture, preset: Preset, rows: tuple[int, int]):
        """Encode rows [y0, y1) of ``tex`` (a frame coming in bands, editor/rest_bands.py) over the
        window's kept image (gpu/screen_cache.py) where that is ``tex``'s size; its key (None: none kept)."""
        kept = self.screen_cache.image
        if kept is None or tuple(kept.size) != tuple(tex.size) or rows[1] <= rows[0]:
            return None if kept is None or tuple(kept.size) != tuple(tex.size) else self.screen_cache.key
        self._passes.encode(tex, 2.0 ** preset.exposure_ev, kept, preset.encoding, (0, 0, *tex.size), self.clipping,
                            (0, rows[0], tex.size[0], rows[1] - rows[0]), view=self._views.textures)
        return self.screen_cache.key

    def kept_key(self, fbo, encoding: str, viewport, exposure_ev: float = 0.0):
        """The screen cache's key where encode_to would copy its kept 8 bits in as they are, else None."""
        if self._radiance is None or self._lean is not None and self._shown is self._lean.color_attachments[0]:
            return None
        key = (self._request(fbo, encoding, viewport, exposure_ev)[3], self._serial)
        return key if self.screen_cache.holds(key) else None

    def show(self, tex: moderngl.Texture, scale: float = 1.0, change=None) -> None:
        """``tex`` (times ``scale``) is the image encode_to encodes now; ``change``: where it
        differs from the image shown before (None: anywhere; (): nowhere; (x, y, w, h))."""
        self._shown, self._shown_scale, self._change = tex, scale, change
        self._serial += 1

    # ---- offscreen ------------------------------------------------------------
    def render_frame(self, preset: Preset, size: tuple[int, int], samples: int = 1) -> moderngl.Framebuffer:
        """Draw and encode into the offscreen RGBA8 target; returns it (not read back). The
        seed strategy's single-sample frame is its own 8-bit framebuffer (gpu/seed.py)."""
        if self.strategy == "seed" and samples <= 1:
            self._activate()
            return self._seed_renderer().draw_lean(preset, size)
        self.draw_samples(preset, size, samples)
        fbo = self.offscreen_target(size)
        self.encode_to(fbo, preset.encoding, exposure_ev=preset.exposure_ev)
        return fbo

    def render_image(self, preset: Preset, size: tuple[int, int], samples: int = 1) -> np.ndarray:
        """Render offscreen; returns (H, W, 3) uint8, top row first. No UI, no gizmos.
        ``samples`` > 1 anti-aliases (the mean of that many jittered passes)."""
        return read_rgb8(self.render_frame(preset, size, samples))

    def render_float(self, preset: Preset, size: tuple[int, int], samples: int = 1,
                     clamp: bool = True) -> np.ndarray:
        """Linear radiance from the float32 target, (H, W, 3) float32, top row first
        (unclamped with one sample; with more, the mean of samples clamped where their
        exposed 8-bit value clips, or of unclamped ones without ``clamp``). The exposure
        is not applied."""
        tex = self.draw_samples(preset, size, samples, clamp)
        data = read_float(tex)[..., :3]
        return data * np.float32(self._shown_scale)

    def offscreen_target(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        """The RGBA8 target render_frame encodes into."""
        return self._passes.offscreen_target(size)

    def finish(self) -> None:
        self.ctx.finish()
