"""View and projection matrices (pyrr, float64). The one module that uses pyrr.

Lighting is done relative to the scene's origin (the centre of its geometry): model
matrices are translated by ``-origin`` and light positions made relative to it in
float64 before they reach float32, so neither large world coordinates nor a far camera
cancel on the GPU. ``view_relative`` puts the eye at the origin; ``scene_view_proj``
maps origin-relative positions to clip space. Matrices are pyrr's row-vector layout,
whose bytes are column-major for GL.
"""

from __future__ import annotations

import math

import numpy as np
from pyrr import matrix44

from .lights import Camera


def eye(camera: Camera) -> np.ndarray:
    return np.asarray(camera.position, dtype=np.float64)


def basis(camera: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World-space unit vectors (right, up, back) of the camera; back = -forward."""
    e = eye(camera)
    f = np.asarray(camera.target, dtype=np.float64) - e
    f /= np.linalg.norm(f)
    r = np.cross(f, np.asarray(camera.up, dtype=np.float64))
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    return r, u, -f


def view_relative(camera: Camera) -> np.ndarray:
    """Look-at matrix with the eye moved to the origin (camera-relative world)."""
    e = eye(camera)
    t = np.asarray(camera.target, dtype=np.float64) - e
    return matrix44.create_look_at(np.zeros(3), t, np.asarray(camera.up, dtype=np.float64),
                                   dtype=np.float64)


def projection(camera: Camera, aspect: float) -> np.ndarray:
    return matrix44.create_perspective_projection(
        camera.fov_y_deg, aspect, camera.near, camera.far, dtype=np.float64)


def model_relative(model: np.ndarray, origin) -> np.ndarray:
    """``model`` followed by a translation by -origin, in float64 (row-vector layout)."""
    return model @ matrix44.create_from_translation(-np.asarray(origin, dtype=np.float64),
                                                    dtype=np.float64)


def scene_view_proj(camera: Camera, aspect: float, origin) -> np.ndarray:
    """Clip-space matrix for positions relative to ``origin`` (float64)."""
    shift = np.asarray(origin, dtype=np.float64) - eye(camera)
    return (matrix44.create_from_translation(shift, dtype=np.float64) @ view_relative(camera)
            @ projection(camera, aspect))


def translation(offset) -> np.ndarray:
    return matrix44.create_from_translation(np.asarray(offset, dtype=np.float64), dtype=np.float64)


def scale(factors) -> np.ndarray:
    return matrix44.create_from_scale(np.asarray(factors, dtype=np.float64), dtype=np.float64)


def rotate_x_minus_90() -> np.ndarray:
    """Exact rotation taking the XY plane (normal +z) to the XZ plane (normal +y)."""
    m = np.eye(4)
    # row-vector layout: v' = v @ m; (x, y, z) -> (x, z, -y)
    m[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
    return m


def normal_matrix(model: np.ndarray) -> np.ndarray:
    """3x3 inverse-transpose of the model's linear part (row-vector layout)."""
    return np.linalg.inv(model[:3, :3]).T


def orbit_position(target, yaw_deg: float, pitch_deg: float, distance: float) -> np.ndarray:
    """Camera position on a sphere around ``target`` (+y up, yaw about y)."""
    y, p = math.radians(yaw_deg), math.radians(pitch_deg)
    offset = np.array([math.cos(p) * math.sin(y), math.sin(p), math.cos(p) * math.cos(y)])
    return np.asarray(target, dtype=np.float64) + distance * offset


def frame_box(camera: Camera, lo, hi) -> tuple[tuple, tuple, float]:
    """(position, target, far) that fit the box [lo, hi] in view along the camera's present
    direction: the target at the box's centre, the distance where its bounding sphere
    fills the vertical field of view, far at least 4 times that distance."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    centre = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 1e-6)
    fwd = np.asarray(camera.target, dtype=np.float64) - np.asarray(camera.position, dtype=np.float64)
    fwd /= np.linalg.norm(fwd)
    dist = radius / math.sin(math.radians(camera.fov_y_deg) / 2)
    pos = centre - fwd * dist
    return tuple(float(v) for v in pos), tuple(float(v) for v in centre), max(camera.far, 4 * dist)
