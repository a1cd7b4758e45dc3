"""Primary rays: the nearest hit per pixel against the floor, boxes, impostor spheres (as
shaders/phong.glsl draws them) or the model's triangles, with the interpolated normal."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..scene.camera import basis
from ..scene.lights import Preset
from .light_terms import _dot
from .model_kd import model_kd, model_specular
from .surface import normal_mapped, surface_alpha, surface_colours


def _skip(cut, skipped):
    """``cut`` (None: nothing) and the faces ``skipped(faces)`` says."""
    return lambda f, u, v: skipped(f) | (False if cut is None else cut(f, u, v))
from .plane import pixel_rays
from .shadows import Geometry, _safe_inverse


@dataclass
class Hits:
    """Primary rays: per pixel the nearest surface in [near, far] of the view depth."""

    P: np.ndarray          # (H, W, 3) world point (0 where nothing is hit)
    N: np.ndarray          # (H, W, 3) unit shading normal
    obj: np.ndarray        # (H, W) occluder id (scenes.py), -1: background
    face: np.ndarray       # (H, W) model face, -1 elsewhere
    kd: np.ndarray | None = None   # (H, W, 3) kd per pixel (a model's own colours), None: the diffuse
    ks: np.ndarray | None = None   # (H, W, 3) ks per pixel (a model's own specular), None: the preset's
    shininess: np.ndarray | None = None   # (H, W) the exponent per pixel, None: the preset's
    occlusion: np.ndarray | None = None   # (H, W) the ambient term's occlusion, None: 1
    emission: np.ndarray | None = None    # (H, W, 3) emitted radiance, None: 0
    Ng: np.ndarray | None = None          # (H, W, 3) a model's unit face normal (None: N is geometric)
    alpha: np.ndarray | None = None       # (H, W) a blended layer's alpha (primary_hits(before=...))


def primary_hits(preset: Preset, geom: Geometry, width: int, height: int,
                 offset: tuple[float, float] = (0.0, 0.0), before: np.ndarray | None = None) -> Hits:
    """The nearest opaque surface per pixel; with ``before`` ((H, W) distances along the
    rays: the opaque hits'), the nearest blended face of the model nearer than that
    (alphaMode BLEND, ``Hits.alpha`` its alpha), with no floor, ground or built-in scene."""
    E = np.asarray(preset.camera.position, dtype=np.float64)
    _, _, back = basis(preset.camera)
    fwd = -back
    rays = pixel_rays(preset, width, height, offset)
    D = rays / np.linalg.norm(rays, axis=-1, keepdims=True)
    cos_f = _dot(D, fwd)                                   # view depth per unit t
    near, far = preset.camera.near, preset.camera.far
    shape = D.shape[:-1]
    best = np.full(shape, np.inf)
    N = np.zeros(D.shape)
    obj = np.full(shape, -1)
    face = np.full(shape, -1)
    kd_img = ks_img = s_img = occ_img = em_img = Ng = alpha_img = None

    def offer(t, normal, oid, fid=None):
        nonlocal best
        depth = t * cos_f
        ok = np.isfinite(t) & (depth >= near) & (depth <= far) & (t < best)
        best = np.where(ok, t, best)
        N[ok] = np.broadcast_to(normal, D.shape)[ok]
        obj[ok] = oid
        if fid is not None:
            face[ok] = fid[ok]

    desc = geom.builtin
    if desc is not None:
        from ..scene.builtin import FLOOR_ID

        with np.errstate(divide="ignore", invalid="ignore"):
            t = -E[1] / D[..., 1]
        P = E + t[..., None] * D
        inside = (t > 0) & (np.abs(P[..., 0]) <= desc.floor_half) & (np.abs(P[..., 2]) <= desc.floor_half)
        offer(np.where(inside, t, np.inf), np.array([0.0, 1.0, 0.0]), FLOOR_ID)
        invD = _safe_inverse(D)
        for k, box in enumerate(desc.boxes):
            t0 = (np.asarray(box.lo) - E) * invD
            t1 = (np.asarray(box.hi) - E) * invD
            tn, tf = np.minimum(t0, t1), np.maximum(t0, t1)
            enter, leave = tn.max(axis=-1), tf.min(axis=-1)
            hit = enter <= leave
            ax_in, ax_out = tn.argmax(axis=-1), tf.argmin(axis=-1)
            for t_face, ax, sign in ((enter, ax_in, -1.0), (leave, ax_out, 1.0)):
                normal = np.zeros(D.shape)
                np.put_along_axis(normal, ax[..., None],
                                  (sign * np.sign(np.take_along_axis(D, ax[..., None], -1))), axis=-1)
                # the outward normal of the face: -sign(D) where the ray enters, +sign(D) where it leaves
                offer(np.where(hit, t_face, np.inf), normal, desc.box_id(k))
        for k, sph in enumerate(desc.spheres):
            C = np.asarray(sph.centre, dtype=np.float64)
            h = C - E
            tca = _dot(h, D)
            q = h - tca[..., None] * D
            d2 = _dot(q, q)
            miss = d2 >= sph.radius ** 2
            thc = np.sqrt(np.maximum(sph.radius ** 2 - d2, 0.0))
            for t_s in (tca - thc, tca + thc):      # the nearer in front of the near plane, else the farther
                t_s = np.where(miss, np.inf, t_s)
                Ps = E + t_s[..., None] * D
                normal = (Ps - C) / sph.radius
                offer(t_s, np.where(np.isfinite(Ps), normal, 0.0), desc.sphere_id(k))
    else:
        from ..scene.builtin import MODEL_ID

        flatD = D.reshape(-1, 3)
        O = np.ascontiguousarray(np.broadcast_to(E, flatD.shape))
        cf = cos_f.reshape(-1)

        limit = None if before is None else before.reshape(-1)

        def in_view(rays, t):
            depth = t * cf[rays, None]
            ok = (depth >= near) & (depth <= far)
            return ok if limit is None else ok & (t < limit[rays, None])

        opaque = geom.opaque if geom.opaque is not None else len(geom.faces)
        if before is None:              # the opaque faces: the blended ones are drawn over them
            cut = geom.cut if opaque == len(geom.faces) else _skip(geom.cut, lambda f: f >= opaque)
        else:
            cut = lambda f, u, v: f < opaque                     # noqa: E731
        t_best, f_best, uv = geom.tree.nearest(O, flatD, in_view, geom.single, cut)
        hit = f_best >= 0
        tri = geom.faces[np.maximum(f_best, 0)]
        w = np.stack([1.0 - uv[:, 0] - uv[:, 1], uv[:, 0], uv[:, 1]], axis=1)[..., None]
        n = np.sum(w * geom.normals[tri], axis=1)
        length = np.linalg.norm(n, axis=1, keepdims=True)
        n = np.where(length > 0, n / np.where(length > 0, length, 1.0), [0.0, 1.0, 0.0])
        mesh = geom.mesh
        table = None if mesh is None else mesh.surface
        if table is not None:           # the hit's material row and its slots' coordinates, interpolated once
            m = table.mat[tri[:, 0]].astype(np.int64)
            uvs = np.sum(w * table.uv[tri].astype(np.float64), axis=1)
        if table is not None and table.normal_maps:
            tangent = np.sum(w * table.tangents[tri].astype(np.float64), axis=1)
            n = normal_mapped(mesh, n, tangent, uvs[:, 0:2], m)
        v = geom.vertices
        fn = np.cross(v[tri[:, 1]] - v[tri[:, 0]], v[tri[:, 2]] - v[tri[:, 0]])
        behind = _dot(fn, flatD) > 0.0
        fl = np.linalg.norm(fn, axis=1, keepdims=True)
        Ng = np.where(hit[:, None] & (fl > 0), fn / np.where(fl > 0, fl, 1.0), 0.0).reshape(D.shape)
        n = np.where(behind[:, None], -n, n)      # double-sided faces seen from behind (single ones are culled)
        best = np.where(hit, t_best, np.inf).reshape(shape)
        N = np.where(hit[:, None], n, 0.0).reshape(D.shape)
        obj = np.where(hit, MODEL_ID, -1).reshape(shape)
        face = f_best.reshape(shape)
        if preset.material.model_colors and mesh is not None and mesh.colors is not None:
            kd = model_kd(mesh, tri, uv, preset.material.diffuse)
            ks, s = model_specular(mesh, tri, preset.material.specular, preset.material.shininess)
            if table is not None and table.colour_maps:
                kd, ks, s, occ, em = surface_colours(mesh, m, uvs[:, 2:4], uvs[:, 4:6], uvs[:, 6:8], kd, ks, s)
                occ_img = np.where(hit, occ, 1.0).reshape(shape)
                em_img = np.where(hit[:, None], em, 0.0).reshape(D.shape)
            kd_img = np.where(hit[:, None], kd, 0.0).reshape(D.shape)
            ks_img = np.where(hit[:, None], ks, 0.0).reshape(D.shape)
            s_img = np.where(hit, s, 1.0).reshape(shape)
        if before is not None:
            alpha = np.zeros(len(f_best))
            if hit.any():
                alpha[hit] = surface_alpha(mesh, m[hit], uvs[hit, 8:10], uvs[hit, 10])
            alpha_img = alpha.reshape(shape)
        if geom.ground is not None and before is None:   # the ground square: the preset's material, normal +y
            from ..scene.builtin import FLOOR_ID

            gx, gz, gy, half = geom.ground
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (gy - E[1]) / D[..., 1]
            Pg = E + np.where(np.isfinite(t), t, 0.0)[..., None] * D
            depth = t * cos_f
            on = (np.isfinite(t) & (t > 0) & (np.abs(Pg[..., 0] - gx) <= half) & (np.abs(Pg[..., 2] - gz) <= half)
                  & (depth >= near) & (depth <= far) & (t < best))
            best = np.where(on, t, best)
            N = np.where(on[..., None], [0.0, 1.0, 0.0], N)
            obj = np.where(on, FLOOR_ID, obj)
            face = np.where(on, -1, face)
            m = preset.material
            if kd_img is not None:
                kd_img = np.where(on[..., None], m.diffuse, kd_img)
                ks_img = np.where(on[..., None], m.specular, ks_img)
                s_img = np.where(on, m.shininess, s_img)
            Ng = np.where(on[..., None], [0.0, 1.0, 0.0], Ng)
            if occ_img is not None:
                occ_img = np.where(on, 1.0, occ_img)
                em_img = np.where(on[..., None], 0.0, em_img)
    covered = np.isfinite(best)
    P = np.where(covered[..., None], E + np.where(covered, best, 0.0)[..., None] * D, 0.0)
    return Hits(P=P, N=N, obj=obj, face=face, kd=kd_img, ks=ks_img, shininess=s_img, occlusion=occ_img,
                emission=em_img, Ng=Ng, alpha=alpha_img)
