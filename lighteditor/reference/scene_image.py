"""The whole scene's reference image: primary rays, every light's terms with shadow rays,
anti-aliasing over the renderer's sample positions, and the mask of pixels to compare
(away from outlines, shadow boundaries, hard spot edges and the model's folds)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..scene.area_lights import drawn_with_size
from ..scene.lighting import cone_cosines, contributes, profiled, unit
from ..scene.lights import AmbientLight, DirectionalLight, PointLight, Preset, SpotLight
from .area_lights import area_terms
from .blocked import direct_sum
from .encode import output_encoding
from .light_terms import _dot, _radiance, direct_light, light_vector, point_light, spot_light
from .plane import PlaneImage, _discontinuities
from .rays import Hits, primary_hits
from .shadows import SHADOW_VISIBLE, Geometry, visibility


def _light_terms(preset: Preset, light, P, N, V, geom: Geometry | None, hits: Hits | None):
    """(contribution, L, dist, shadow bit or None) of one direct light at P."""
    m = preset.material
    kd, ks, s = (None, None, None) if hits is None else (hits.kd, hits.ks, hits.shininess)
    if isinstance(light, DirectionalLight):
        L = np.broadcast_to(-unit(light.direction), P.shape)
        c = direct_light(_radiance(light), L, N, V, m, kd, ks, s)
        dist = np.full(P.shape[:-1], 3.0e38)
    elif isinstance(light, PointLight):
        L, dist = light_vector(light.position, P, N)
        c = point_light(light, P, N, V, m, kd, ks, s)
    else:
        L, dist = light_vector(light.position, P, N)
        c = spot_light(light, P, N, V, m, kd, ks, s)
    vis = None
    if geom is not None and light.cast_shadows:
        vis = np.ones(P.shape[:-1])
        need = (c.max(axis=-1) > 0.0) & (hits.obj >= 0)
        if need.any():
            vis[need] = visibility(geom, P[need], L[need], dist[need], hits.obj[need], hits.face[need])
        visible = c.max(axis=-1) > SHADOW_VISIBLE
        c = c * vis[..., None]
        vis = np.where(visible, vis, 1.0)     # for the boundary mask: only shadows that show
    return c, L, dist, vis


def shade_scene(preset: Preset, hits: Hits, geom: Geometry | None, progress=None):
    """Linear radiance at the hit points (background elsewhere), with shadows where
    ``geom`` is given, and per casting light its visibility (for the boundary mask); a
    model's emission added."""
    P, N = hits.P, hits.N
    covered = hits.obj >= 0
    Nn = np.where(covered[..., None], N, [0.0, 1.0, 0.0])
    E = np.asarray(preset.camera.position, dtype=np.float64)
    Vv = E - P
    dist = np.linalg.norm(Vv, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        V = np.where((dist > 0)[..., None], Vv / np.where(dist > 0, dist, 1.0)[..., None], Nn)
    m = preset.material
    kd = np.asarray(m.diffuse, dtype=np.float64) if hits.kd is None else hits.kd
    c = np.zeros(P.shape)
    bits = []
    ambient_kd = kd if hits.occlusion is None else kd * hits.occlusion[..., None]
    for light in preset.lights:
        if contributes(light) and isinstance(light, AmbientLight):
            c = c + _radiance(light) * ambient_kd
    if hits.emission is not None:
        c = c + hits.emission
    # every light that casts no shadow here: in blocks of lights against blocks of pixels
    # (and every light shaped by an IES profile: one by one, through light_terms.py's ies_factor)
    casting = [x for x in preset.lights if contributes(x) and not drawn_with_size(x)
               and (geom is not None and getattr(x, "cast_shadows", False) or profiled(x))]
    plain = [x for x in preset.lights if contributes(x) and not isinstance(x, AmbientLight) and x not in casting
             and not drawn_with_size(x)]
    areas = [x for x in preset.lights if contributes(x) and drawn_with_size(x)]
    if (plain or areas) and covered.any():
        pick = covered.reshape(-1)
        flat = lambda a: a.reshape(-1, *a.shape[2:])[pick]          # noqa: E731
        ks = np.asarray(m.specular, dtype=np.float64) if hits.ks is None else flat(hits.ks)
        s = m.shininess if hits.shininess is None else flat(hits.shininess)
        kd_p = kd if hits.kd is None else flat(hits.kd)
        if plain:
            c.reshape(-1, 3)[pick] += direct_sum(plain, flat(P), flat(Nn), flat(V), kd_p, ks, s, progress)
        for light in areas:                     # lights with a size: over their surface (area_lights.py)
            c.reshape(-1, 3)[pick] += area_terms(light, flat(P), flat(Nn), flat(V), kd_p, ks, s)
    for light in casting:                       # each with its shadow rays, where it reaches
        term, _, _, vis = _light_terms(preset, light, P, Nn, V, geom, hits)
        c = c + term
        if vis is not None:
            bits.append(vis)
    bg = np.asarray(preset.background, dtype=np.float64)
    return np.where(covered[..., None], c, bg), bits


@dataclass
class SceneImage:
    """Reference of any scene (rows top to bottom); with several samples, ``linear`` is the
    mean of the samples' radiance clamped to [0, 1]."""

    linear: np.ndarray
    covered: np.ndarray     # (H, W) the pixel centre sees geometry
    reliable: np.ndarray    # (H, W) where the test compares (see render_scene)
    encoding: object        # "srgb", "linear" or a view transform (reference/encode.py)
    samples: int = 1
    exposure: float = 1.0   # 2^exposure_ev: radiance times this before the encoding

    encoded = PlaneImage.encoded
    image8 = PlaneImage.image8


def _edges(a: np.ndarray) -> np.ndarray:
    """Pixels whose value differs from a 4-neighbour's."""
    out = np.zeros(a.shape[:2], bool)
    dx = np.any((a[:, 1:] != a[:, :-1]).reshape(a.shape[0], a.shape[1] - 1, -1), axis=-1)
    dy = np.any((a[1:] != a[:-1]).reshape(a.shape[0] - 1, a.shape[1], -1), axis=-1)
    out[:, 1:] |= dx
    out[:, :-1] |= dx
    out[1:] |= dy
    out[:-1] |= dy
    return out


def _dilate(mask: np.ndarray, r: int) -> np.ndarray:
    h, w = mask.shape
    out = mask.copy()
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            shifted = np.zeros_like(mask)
            ys = slice(max(0, dy), h + min(0, dy))
            xs = slice(max(0, dx), w + min(0, dx))
            yd = slice(max(0, -dy), h + min(0, -dy))
            xd = slice(max(0, -dx), w + min(0, -dx))
            shifted[yd, xd] = mask[ys, xs]
            out |= shifted
    return out


def _fold_lines(hits: Hits, width: int) -> np.ndarray:
    """Within one object, neighbours on different surfaces (a model occluding itself):
    the neighbour's point lies far off this pixel's tangent plane (its face's plane, for a
    model: a normal map turns the shading normal off the surface)."""
    P, N = hits.P, (hits.N if hits.Ng is None else hits.Ng)
    out = np.zeros(P.shape[:2], bool)
    for axis in (0, 1):
        a = [slice(None)] * 2
        b = [slice(None)] * 2
        a[axis], b[axis] = slice(1, None), slice(None, -1)
        d = P[tuple(a)] - P[tuple(b)]
        dist = np.linalg.norm(d, axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            off = np.maximum(np.abs(_dot(d, N[tuple(a)])), np.abs(_dot(d, N[tuple(b)]))) / dist
        both = (hits.obj[tuple(a)] >= 0) & (hits.obj[tuple(b)] >= 0)
        fold = both & (dist > 0) & (off > 0.3)
        out[tuple(a)] |= fold
        out[tuple(b)] |= fold
    return out


def _creases(hits: Hits, geom: Geometry) -> np.ndarray:
    """Pixels next to a crease of the model (an edge its normals do not share: flat faces,
    authored hard edges), where a pixel centre on the edge itself may take either face:
    neighbours on different faces whose second face's normals, interpolated at the first
    pixel's point, differ from its own normal."""
    out = np.zeros(hits.obj.shape, bool)
    if geom is None or geom.faces is None:
        return out
    V, Nv, F = geom.vertices, geom.normals, geom.faces
    for axis in (0, 1):
        a = [slice(None)] * 2
        b = [slice(None)] * 2
        a[axis], b[axis] = slice(1, None), slice(None, -1)
        fa, fb = hits.face[tuple(a)], hits.face[tuple(b)]
        pick = (fa >= 0) & (fb >= 0) & (fa != fb)
        if not pick.any():
            continue
        P = hits.P[tuple(a)][pick]
        tri = F[fb[pick]]
        v0, v1, v2 = V[tri[:, 0]], V[tri[:, 1]], V[tri[:, 2]]
        e1, e2, d = v1 - v0, v2 - v0, P - v0
        d11, d12, d22 = _dot(e1, e1), _dot(e1, e2), _dot(e2, e2)
        d1, d2 = _dot(d, e1), _dot(d, e2)
        den = d11 * d22 - d12 * d12
        with np.errstate(divide="ignore", invalid="ignore"):
            u = (d22 * d1 - d12 * d2) / den
            v = (d11 * d2 - d12 * d1) / den
            n = (1 - u - v)[:, None] * Nv[tri[:, 0]] + u[:, None] * Nv[tri[:, 1]] + v[:, None] * Nv[tri[:, 2]]
            n /= np.linalg.norm(n, axis=-1, keepdims=True)
        jump = ~(np.abs(n - hits.N[tuple(a)][pick]).max(axis=-1) < 1e-3)
        hit = np.zeros(pick.shape, bool)
        hit[pick] = jump
        out[tuple(a)] |= hit
        out[tuple(b)] |= hit
    return out


def render_scene(preset: Preset, width: int, height: int, samples: int = 1, shadows: bool = True,
                 margin_px: int = 2, geometry: Geometry | None = None, clamp: bool = True,
                 progress=None) -> SceneImage:
    """Ray-cast the whole scene (floor, boxes, spheres or the model) with shadow rays.

    With one sample: ``reliable`` excludes pixels within ``margin_px`` of an object's
    outline, of a shadow's boundary and of a hard spot edge, where the model itself is
    discontinuous (see ``_discontinuities``), and next to a crease (``_creases``). With several, ``linear`` is the mean over
    the same sample positions as the renderer (lighteditor/scene/samples.py) of the clamped
    radiance, and ``reliable`` excludes only pixels where a sample lies within 0.02 px of
    an outline, a shadow boundary or a crease of the model (where its normal jumps), or on
    a discontinuity (outlines themselves are compared); each sample is clamped where its
    exposed value (times 2^exposure_ev) leaves [0, 1], unless ``clamp`` is False (linear
    HDR output: the plain mean). ``geometry``: what the rays meet,
    where the caller read the model itself (:meth:`Geometry.of_triangles`); by default the
    preset's scene or model file. ``progress``: called with (blocks done, blocks in all)
    as the lights are summed (progress.py draws a bar of it)."""
    from ..io.ies.lights import attach_profiles
    from ..scene.samples import sample_offsets

    attach_profiles(preset)                    # IES files named and not read yet
    geom = geometry if geometry is not None else Geometry.of(preset)
    shadow_geom = geom if shadows else None
    offsets = sample_offsets(samples)
    k = 2.0 ** preset.exposure_ev
    out = output_encoding(preset)                # a view transform takes the radiance unclamped
    clamp = clamp and isinstance(out, str)
    acc = np.zeros((height, width, 3))
    reliable = np.ones((height, width), bool)
    covered = None
    for j, off in enumerate(offsets):
        hits = primary_hits(preset, geom, width, height, off)
        linear, bits = shade_scene(preset, hits, shadow_geom,
                                   None if progress is None else _stage(progress, 2 * j, 2 * len(offsets)))
        layer = None
        if geom.opaque is not None:
            linear, layer = _blend_layer(preset, geom, shadow_geom, hits, linear, width, height, off)
        ks_max = None if hits.ks is None else float(hits.ks.max(initial=0.0))
        bad = _discontinuities(preset, hits.P, hits.N, ks_max, where=hits.obj >= 0,
                               progress=None if progress is None else _stage(progress, 2 * j + 1, 2 * len(offsets)))
        if samples == 1:
            ident = np.stack([hits.obj] + [b for b in bits] + ([] if layer is None else [layer]), axis=-1)
            edge = _edges(ident) | _fold_lines(hits, width) | _spot_edges(preset, hits)
            reliable = ~_dilate(edge | bad, margin_px) & ~_creases(hits, geom)
            covered = hits.obj >= 0
            return SceneImage(linear, covered, reliable, out, 1, k)
        acc += np.clip(linear, 0.0, 1.0 / k) if clamp else linear
        if covered is None:
            covered = hits.obj >= 0
        reliable &= ~bad
        for jit in ((0.02, 0.0), (-0.02, 0.0), (0.0, 0.02), (0.0, -0.02)):
            h2 = primary_hits(preset, geom, width, height, (off[0] + jit[0], off[1] + jit[1]))
            _, bits2 = shade_scene(preset, h2, shadow_geom)
            same = h2.obj == hits.obj
            # a model's crease (flat faces, authored hard edges): the normal jumps there
            same &= np.abs(h2.N - hits.N).max(axis=-1) < 1e-3
            for b1, b2 in zip(bits, bits2):
                same &= b1 == b2
            reliable &= same
    return SceneImage(acc / len(offsets), covered, reliable, out, samples, k)


def _blend_layer(preset, geom, shadow_geom, hits, linear, width, height, off):
    """``linear`` with the nearest blended face in front of each pixel's opaque hit laid
    over it (alpha x its radiance + (1 - alpha) x what is behind), and the layer's face per
    pixel (-1: none), for the outline mask. One layer: where blended faces overlap, the GPU's
    back-to-front order of whole meshes decides, which this does not mirror."""
    E = np.asarray(preset.camera.position, dtype=np.float64)
    behind = np.where(hits.obj >= 0, np.linalg.norm(hits.P - E, axis=-1), np.inf)
    top = primary_hits(preset, geom, width, height, off, before=behind)
    over = top.obj >= 0
    if not over.any():
        return linear, top.face
    lit, _ = shade_scene(preset, top, shadow_geom)
    a = np.where(over, top.alpha, 0.0)[..., None]
    return np.where(over[..., None], a * lit + (1.0 - a) * linear, linear), top.face


def _stage(progress, k: int, n: int):
    """Stage k of n (per sample: the lights' sum, the discontinuity mask) as one bar."""
    return lambda done, total: progress(k * total + done, n * total)


def _spot_edges(preset: Preset, hits: Hits) -> np.ndarray:
    """Pixels on either side of a hard spot edge (the cone's inside bit changes)."""
    bits = []
    for light in preset.lights:
        if isinstance(light, SpotLight) and contributes(light):
            _, co, hard = cone_cosines(light.inner_cone_deg, light.outer_cone_deg)
            if hard:
                L, _ = light_vector(light.position, hits.P, hits.N)
                bits.append(_dot(-L, unit(light.direction)) >= co)
    if not bits:
        return np.zeros(hits.obj.shape, bool)
    return _edges(np.stack(bits, axis=-1))
