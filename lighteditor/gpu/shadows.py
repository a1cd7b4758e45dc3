"""Shadow data for the shader (shaders/include/shadows.glsl): the occluders of a scene
and, per light, which of them can block it. The renderer is the conductor: it asks for
the occluder uniforms once per program and frame, and for the masks when it packs lights.

Occluders are the built-in scene's floor, boxes and spheres (lighteditor/scene/builtin.py) or the
user's model through its bounding-volume hierarchy (lighteditor/gpu/bvh.py, built once per
model, the first time a light casts on it: a light's edit never rebuilds it).

Per light, a bit mask of the occluders that can block any point it lights (bit 0: the
floor, 1 + k: box k, 9 + k: sphere k, 17: the model); the shader skips the others. The
masks only skip tests that cannot succeed, so the image is unchanged (the float64
reference traces every occluder, which checks that):
- the floor cannot block a light above it (or a directional light shining downwards)
  from any point on or above it, and every point of the built-in scenes is;
- a spot light lights only points inside its cone, and a segment from such a point to
  the apex lies inside the cone (a cone is convex): an occluder wholly outside the
  cone cannot block it.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from ..scene.builtin import FLOOR_ID
from .programs import BVH_BUFFERS, BVH_TEXTURES

MAX_OCCLUDERS = 8       # boxes, and spheres, the shader holds (MAX_BOXES, MAX_SPHERES)
MODEL_BIT = 17
USE_BUFFERS = True      # shader storage buffers where the context has GL 4.3 (tests turn it off)


def _uniform(prog, name, value) -> None:
    if name in prog:
        prog[name].value = value


def _bytes(prog, name, data: bytes) -> None:
    if name in prog:
        prog[name].write(data)


def bind_occluders(prog: moderngl.Program, parts) -> None:
    """Set the occluder uniforms (and the model's textures) of ``parts`` on ``prog``."""
    o = np.asarray(parts.origin, dtype=np.float64)
    desc = parts.builtin
    if desc is None:
        _uniform(prog, "u_floor", (0.0, 0.0, -1.0, 0.0))
        _uniform(prog, "u_num_boxes", 0)
        _uniform(prog, "u_num_spheres", 0)
    else:
        assert len(desc.boxes) <= MAX_OCCLUDERS and len(desc.spheres) <= MAX_OCCLUDERS
        _uniform(prog, "u_floor", (float(desc.floor_half), float(-o[1]), float(FLOOR_ID), 0.0))
        lo = np.zeros((MAX_OCCLUDERS, 4), np.float32)
        hi = np.zeros((MAX_OCCLUDERS, 4), np.float32)
        for k, box in enumerate(desc.boxes):
            lo[k, :3] = np.asarray(box.lo) - o
            hi[k, :3] = np.asarray(box.hi) - o
            lo[k, 3] = desc.box_id(k)
        sph = np.zeros((MAX_OCCLUDERS, 4), np.float32)
        for k, sp in enumerate(desc.spheres):
            sph[k, :3] = np.asarray(sp.centre) - o
            sph[k, 3] = sp.radius
        _uniform(prog, "u_num_boxes", len(desc.boxes))
        _bytes(prog, "u_box_lo", lo.tobytes())
        _bytes(prog, "u_box_hi", hi.tobytes())
        _uniform(prog, "u_num_spheres", len(desc.spheres))
        _bytes(prog, "u_spheres", sph.tobytes())
        _uniform(prog, "u_sphere_base", desc.sphere_id(0))
    if parts.shadow_tex is not None:
        nodes, tris, kind = parts.shadow_tex
        if kind == BVH_BUFFERS:
            nodes.bind_to_storage_buffer(3)
            tris.bind_to_storage_buffer(4)
        else:
            nodes.use(3)
            tris.use(4)
            _uniform(prog, "u_bvh", 3)
            _uniform(prog, "u_tris", 4)
        _uniform(prog, "u_model_eps", float(parts.model_eps))


def model_textures(ctx: moderngl.Context, parts) -> bool:
    """Build the model's hierarchy once, as (nodes, triangles, kind): shader storage buffers
    (``BVH_BUFFERS``) on GL 4.3 or later, else float textures (``BVH_TEXTURES``), the
    shader's MODEL_BVH. True when it was built now."""
    if parts.shadow_tex is not None:
        return False
    from . import bvh

    mesh = parts.mesh
    faces = mesh.indices.reshape(-1, 3).astype(np.int64)
    tree = bvh.build(mesh.positions, faces)
    kind = BVH_BUFFERS if USE_BUFFERS and ctx.version_code >= 430 else BVH_TEXTURES
    stored = []
    o = np.asarray(parts.origin, dtype=np.float64) - mesh.origin       # (the vertices are relative to mesh.origin)
    for data in (bvh.node_texels(tree, o), bvh.triangle_texels(tree, mesh.positions, faces, o)):
        if kind == BVH_BUFFERS:
            stored.append(ctx.buffer(data.tobytes()))
            continue
        t = ctx.texture((bvh.TEX_WIDTH, len(data) // bvh.TEX_WIDTH), 4, data.tobytes(), dtype="f4")
        t.filter = (moderngl.NEAREST, moderngl.NEAREST)
        stored.append(t)
    parts.shadow_tex = (stored[0], stored[1], kind)
    return True


def model_storage(ctx: moderngl.Context, parts) -> int:
    """The MODEL_BVH a frame casting shadows on ``parts`` compiles: 0 without a model, else
    the kind its hierarchy is stored as (built here the first time)."""
    if parts.mesh is None:
        return 0
    model_textures(ctx, parts)
    return parts.shadow_tex[2]


def _all_bits(parts) -> int:
    desc = parts.builtin
    if desc is None:
        return 1 << MODEL_BIT
    bits = 1 << 0
    for k in range(len(desc.boxes)):
        bits |= 1 << (1 + k)
    for k in range(len(desc.spheres)):
        bits |= 1 << (9 + k)
    return bits


def _in_cone(apex, axis, cos_half, centre, radius) -> bool:
    """Whether a sphere may reach into the cone (apex, unit axis, half-angle), conservatively."""
    v = np.asarray(centre, dtype=np.float64) - apex
    d = float(np.linalg.norm(v))
    if d <= radius * (1 + 1e-9):
        return True
    half = math.acos(max(-1.0, min(1.0, cos_half)))
    angle = math.acos(max(-1.0, min(1.0, float(np.dot(v, axis)) / d)))
    return angle - math.asin(min(1.0, radius / d)) < half + 1e-6


def occluder_masks(parts, dirs, points, spots) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per light of each list (directional, point, spot), the occluder bits it is traced against."""
    from ..scene.lighting import cone_cosines, unit

    full = _all_bits(parts)
    desc = parts.builtin
    floor_y = 0.0
    out_d = np.full(len(dirs), full, np.int64)
    out_p = np.full(len(points), full, np.int64)
    out_s = np.full(len(spots), full, np.int64)
    if desc is None:
        return out_d, out_p, out_s
    for i, x in enumerate(dirs):
        if x.direction[1] < 0:
            out_d[i] &= ~1
    for i, x in enumerate(points):
        if x.position[1] > floor_y:
            out_p[i] &= ~1
    for i, x in enumerate(spots):
        bits = full & ~1 if x.position[1] > floor_y else full
        apex = np.asarray(x.position, dtype=np.float64)
        axis = unit(x.direction)
        _, co, _ = cone_cosines(x.inner_cone_deg, x.outer_cone_deg)
        for k, box in enumerate(desc.boxes):
            if not _in_cone(apex, axis, co, box.centre, box.size * math.sqrt(3.0) / 2):
                bits &= ~(1 << (1 + k))
        for k, sph in enumerate(desc.spheres):
            if not _in_cone(apex, axis, co, sph.centre, sph.radius):
                bits &= ~(1 << (9 + k))
        out_s[i] = bits
    return out_d, out_p, out_s
