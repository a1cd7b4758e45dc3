"""Each light's visible footprint (docs/audit.md): the pixels where removing that light alone
changes the output by at least half an 8-bit step (any channel, before rounding, after the
exposure and the encoding), and the largest such change.

How: the whole preset's radiance C once (exact strategy, single sample, shadows as the
renderer has them); the scene without lights once (a model's emission: what every image holds
whatever the lights); then each light alone, whose image less that one is its contribution c.
A light's change at a pixel is ``encode(C) - encode(C - c)`` in steps. Before any light is
drawn alone, the culling bounds (gpu/culling.py) bound its contribution over every visible
piece of the scene from above, and everything else's from below; where the encoded difference of
the two stays under half a step on every visible piece (the encoding is concave and clips at 1,
so no pixel can move more), the light is not drawn: its footprint is 0. The reason a light
changes nothing is said where it is known: disabled, zero intensity, out of view, facing away
(its bound is 0 on every piece in view), below half a step."""

from __future__ import annotations

import numpy as np

from ..gpu.culling import _bounds, encode_output, sized_bounds, visible_pieces
from ..gpu.geometry import kd_range, ks_bound
from ..gpu.packing import drawn
from ..gpu.relight import box_extents, screen_rect
from ..io.ies.lights import attach_profiles
from ..scene import camera as cam
from ..scene.area_lights import drawn_with_size
from ..scene.lighting import contributes
from ..scene.lights import AmbientLight, PointLight, Preset, SpotLight
from .results import HALF_STEP, Audit, LightFootprint

__all__ = ["audit", "audit_steps"]


def _label(x, i: int) -> str:
    return x.name or f"{x.type} {i}"


def _bound_reasons(r, preset: Preset, size) -> tuple[dict[int, str], dict[int, tuple | None]]:
    """Per point, spot or light with a size (index in the preset) proven to move no pixel by half a step,
    why: out of view, facing away, below half a step; and per such light the pixel rectangle
    (x, y, w, h, GL's y up) outside which it adds nothing at all (its bound is 0 on every
    piece in view there; None: nowhere), the part of the frame it is drawn alone over."""
    parts = r.scene_parts(preset)
    pieces = parts.pieces
    w, h = size
    visible = visible_pieces(pieces, cam.scene_view_proj(preset.camera, w / h, (0.0, 0.0, 0.0)))
    m = preset.material
    flat = np.any(pieces.normal != 0, axis=1)[None]
    shaded = [(i, drawn(x)) for i, x in enumerate(preset.lights)
              if contributes(x) and (isinstance(x, (PointLight, SpotLight)) or drawn_with_size(x))]
    if not shaded or not visible.any():
        return {i: "out of view" for i, _ in shaded}, {i: None for i, _ in shaded}
    kr = kd_range(preset, parts)
    ups, lows = {}, {}
    eye = np.asarray(preset.camera.position, float)
    for kind in ("point", "spot", "area"):
        group = [(i, x) for i, x in shaded if (kind == "area") == drawn_with_size(x) and (kind == "area" or x.type == kind)]
        if group:
            if kind == "area":      # a light with a size (a spot with a radius among them): gpu/area_bounds.py
                up, low = sized_bounds([x for _, x in group], pieces, m, eye, flat, kr, ks_bound(preset, parts))
            else:
                up, low = _bounds(kind, [x for _, x in group], pieces, m, eye, flat, r.shadows, kr,
                                  ks_bound(preset, parts))
            for j, (i, _) in enumerate(group):
                ups[i], lows[i] = up[j], low[j]
    kd_lo = np.asarray(m.diffuse if kr is None else kr[0], dtype=np.float64)
    ambient = sum(x.intensity * np.asarray(x.color, dtype=np.float64) for x in preset.lights
                  if contributes(x) and isinstance(x, AmbientLight))
    floor = float(np.min(np.asarray(ambient) * kd_lo)) if not isinstance(ambient, int) else 0.0
    low_all = floor + sum(lows.values())
    exposure = 2.0 ** preset.exposure_ev
    extents = box_extents(pieces.lo, pieces.hi, cam.scene_view_proj(preset.camera, w / h, (0.0, 0.0, 0.0)))
    out, rects = {}, {}
    for i, up in ups.items():
        reach = visible & ((up.max(axis=-1) if up.ndim > 1 else up) > 0.0)
        rects[i] = screen_rect(extents[reach], size) if reach.any() else None
        others = np.maximum(low_all - lows[i], 0.0)
        err = (encode_output(others + up, preset.encoding, exposure)
               - encode_output(others, preset.encoding, exposure)) * 255.0
        if float(err[visible].max(initial=0.0)) < HALF_STEP:
            if not (up > 0).any():
                out[i] = "facing away (no surface gets any of it)"
            elif float(err.max(initial=0.0)) >= HALF_STEP:
                out[i] = "out of view"
            else:
                out[i] = "below half a step (bounded)"
    return out, rects


def resolve_or_standard(preset: Preset):
    """``preset``'s view transform (color.View), or None for standard and for a view that
    cannot be applied (the image is drawn as standard then: gpu/view_transform.py)."""
    from ..color import ViewError, resolve, spec_of

    try:
        return resolve(spec_of(preset))
    except ViewError:
        return None


def audit(renderer, preset: Preset, size=(640, 360)) -> Audit:
    """The footprint of every light of ``preset`` at ``size`` through ``renderer`` (its
    strategy is set to exact for the images and put back)."""
    steps = audit_steps(renderer, preset, size)
    while True:
        try:
            next(steps)
        except StopIteration as done:
            return done.value


def _radiance(r, preset: Preset, size, band_ms, progress, rect=None, kept=None):
    """``r.render_float(preset, size)``; with ``band_ms``, drawn in bands of about that many
    ms (gpu/bands.py: bit for bit the whole pass), yielding ``progress`` after each. With
    ``rect`` (x, y, w, h, GL's y up), only that part of the frame is drawn and read back (its
    rows top first). ``kept``: a one-item list holding the target drawn into, kept for the
    next call (its caller releases it), else the target is released here."""
    if band_ms is None and rect is None:
        return r.render_float(preset, size)
    from ..gpu.bands import BandedPass

    job = BandedPass(r, preset, size, budget_ms=band_ms or 1.0, ms_per_row=0 if band_ms is None else None,
                     rect=rect, target=kept[0] if kept else None)
    if kept is not None:
        kept[0] = job.target
    while not job.step():
        yield progress
    try:
        x, y, w, h = job.rect
        data = job.target[2].read(viewport=(x, y, w, h), components=4, dtype="f4")
        return np.frombuffer(data, np.float32).reshape(h, w, 4)[::-1, :, :3]
    finally:
        if kept is None:
            for obj in job.target:
                obj.release()


def audit_steps(renderer, preset: Preset, size=(640, 360), band_ms: float | None = None):
    """:func:`audit` a step at a time (the editor's, at rest: editor/footprint_view.py): a
    generator yielding (lights done, lights) after the whole image and after each light
    drawn alone (with ``band_ms``, also after each band of them, each drawn in about that
    many ms: the editor's frame budget); its return value is the :class:`Audit`. The
    renderer is the caller's between steps only if it does not draw with it meanwhile."""
    w, h = (int(size[0]), int(size[1]))
    attach_profiles(preset)
    r = renderer
    strategy = r.strategy
    r.strategy = "exact"
    kept = [None]                       # one target for the lights drawn alone
    try:
        n = len(preset.lights)
        full = yield from _radiance(r, preset, (w, h), band_ms, (0, n))
        dark = preset.copy()
        dark.lights, dark.background = [], (0.0, 0.0, 0.0)
        emission = yield from _radiance(r, dark, (w, h), band_ms, (0, n))
        view = resolve_or_standard(preset)
        # a view's steps are not bounded (its slope is OCIO's): every light adding anything in view
        # is measured through it
        reasons, rects = _bound_reasons(r, preset, (w, h))
        settled = reasons if view is None else {i: why for i, why in reasons.items() if rects[i] is None}
        k = 2.0 ** preset.exposure_ev

        def encoded(radiance):
            if view is None:
                return encode_output(radiance, preset.encoding, k)
            return view.apply(np.maximum(radiance * k, 0.0))

        enc_full = encoded(full.astype(np.float64))
        count = np.zeros((h, w), np.int32)
        out = []
        yield 0, n
        for i, x in enumerate(preset.lights):
            fp = LightFootprint(i, _label(x, i), x.type, x.enabled)
            out.append(fp)
            if not x.enabled:
                fp.reason = "disabled"
                continue
            if not contributes(x):
                fp.reason = "zero intensity or black"
                continue
            if i in settled:
                fp.reason = settled[i]
                continue
            alone = dark.copy()
            alone.lights = [x]
            # drawn over only its rectangle (where its bound leaves it anything): it adds nothing elsewhere
            rx, ry, rw, rh = rect = rects.get(i) or (0, 0, w, h)
            part = (slice(h - ry - rh, h - ry), slice(rx, rx + rw))
            c = (yield from _radiance(r, alone, (w, h), band_ms, (i, n), rect, kept)).astype(np.float64) - emission[part]
            change = np.abs(enc_full[part] - encoded(np.maximum(full[part] - c, 0.0))) * 255.0
            change = change.max(axis=-1)
            moved = change >= HALF_STEP
            fp.drawn, fp.pixels, fp.max_steps = True, int(moved.sum()), round(float(change.max(initial=0.0)), 4)
            fp.shaded = rw * rh
            count[part] += moved
            if not fp.pixels:
                fp.reason = "below half a step"
            yield i + 1, n
    finally:
        r.strategy = strategy
        r.mark_dirty()
        for obj in kept[0] or ():
            obj.release()
    return Audit(out, (w, h), count)
