"""Meshes of the user's own model (glTF/GLB or OBJ, through trimesh), drawn with the
preset's material. Numpy only: the renderer makes the GPU buffers."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

MODEL_SUFFIXES = (".glb", ".gltf", ".obj")


class ModelError(ValueError):
    """A model file that cannot be loaded; the message names the file."""


@dataclass
class Mesh:
    positions: np.ndarray   # (N, 3) float32, model units
    normals: np.ndarray     # (N, 3) float32, unit
    indices: np.ndarray     # (M,) uint32, triangles

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.positions.min(axis=0).astype(np.float64), self.positions.max(axis=0).astype(np.float64)


def load_mesh(path: str | Path) -> Mesh:
    """All triangles of the file in one mesh (scene-graph transforms applied)."""
    p = Path(path)
    if p.suffix.lower() not in MODEL_SUFFIXES:
        raise ModelError(f"{p}: not a model file (use {', '.join(MODEL_SUFFIXES)})")
    if not p.is_file():
        raise ModelError(f"{p}: no such file")
    try:
        import logging

        import trimesh

        logging.getLogger("trimesh").setLevel(logging.ERROR)   # its fallbacks are not errors
        mesh = trimesh.load(str(p), force="mesh")
    except Exception as e:  # noqa: BLE001 - trimesh raises many kinds for bad files
        raise ModelError(f"{p}: cannot load the model: {e}") from None
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    verts = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64)
    if len(faces) == 0 or len(verts) == 0:
        raise ModelError(f"{p}: the model has no triangles")
    if not np.all(np.isfinite(verts)):
        raise ModelError(f"{p}: the model has vertices that are not finite numbers")
    normals = np.asarray(mesh.vertex_normals, dtype=np.float64)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.where(length > 0, normals / np.where(length > 0, length, 1.0), [0.0, 1.0, 0.0])
    return Mesh(verts.astype(np.float32), normals.astype(np.float32), faces.reshape(-1).astype(np.uint32))
