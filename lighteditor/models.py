"""Meshes of the user's own model (glTF/GLB or OBJ, through trimesh), drawn with the
preset's material. Numpy only: the renderer makes the GPU buffers."""

from __future__ import annotations

import io
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .gltf_check import GltfStructureError, check_document, read_document
from .presets import one_line
from .reads import TooLarge, read_limited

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


MAX_BYTES = 256 * 2**20          # the largest model file (and glTF buffers, in all) read
MAX_TRIANGLES = 10_000_000        # ~0.5 GB of vertex data on the GPU at most
LARGEST = 1e15                    # coordinates, as the preset's numbers (float32 on the GPU)


def load_mesh(path: str | Path) -> Mesh:
    """All triangles of the file in one mesh (scene-graph transforms applied). Every
    failure is a :class:`ModelError` naming the file: a folder, an empty, truncated or
    oversized file (limit :data:`MAX_BYTES`, :data:`MAX_TRIANGLES`), a glTF whose nodes
    form a cycle, vertices that are not finite or beyond 1e15, indices out of range."""
    p = Path(path)
    if p.suffix.lower() not in MODEL_SUFFIXES:
        raise ModelError(f"{p}: not a model file (use {', '.join(MODEL_SUFFIXES)})")
    try:
        data = read_limited(p, MAX_BYTES, "model")
    except FileNotFoundError:
        raise ModelError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise ModelError(f"{p}: is a folder, not a model file") from None
    except TooLarge as e:
        raise ModelError(str(e)) from None
    except OSError as e:
        raise ModelError(f"{p}: cannot read: {e.strerror or e}") from None
    if p.suffix.lower() in (".glb", ".gltf"):
        try:
            check_document(read_document(data, p.suffix.lower() == ".glb"), MAX_BYTES)
        except GltfStructureError as e:
            raise ModelError(f"{p}: {e}") from None
    elif not data.strip():
        raise ModelError(f"{p}: the file is empty")
    elif b"\x00" in data:
        raise ModelError(f"{p}: not an OBJ file: it contains NUL bytes (not text)")
    try:
        import logging

        import trimesh

        logging.getLogger("trimesh").setLevel(logging.ERROR)   # its fallbacks are not errors
        with np.errstate(all="ignore"):
            mesh = trimesh.load(io.BytesIO(data), file_type=p.suffix.lower()[1:], force="mesh",
                                process=False, resolver=_resolver(p))
    except MemoryError:
        raise ModelError(f"{p}: cannot load the model: out of memory") from None
    except Exception as e:  # noqa: BLE001 - trimesh raises many kinds for bad files
        raise ModelError(f"{p}: cannot load the model: {one_line(str(e) or type(e).__name__)}") from None
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))))
    verts = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))))
    if len(faces) == 0 or len(verts) == 0:
        raise ModelError(f"{p}: the model has no triangles")
    if len(faces) > MAX_TRIANGLES:
        raise ModelError(f"{p}: too many triangles ({len(faces):,}; the limit is {MAX_TRIANGLES:,})")
    if faces.ndim != 2 or faces.shape[1] != 3 or not np.issubdtype(faces.dtype, np.integer) \
            or faces.min() < 0 or faces.max() >= len(verts):
        raise ModelError(f"{p}: the model has triangles whose vertex indices are out of range")
    if verts.ndim != 2 or verts.shape[1] != 3 or not np.all(np.isfinite(verts)):
        raise ModelError(f"{p}: the model has vertices that are not finite numbers")
    if np.abs(verts).max() > LARGEST:
        raise ModelError(f"{p}: the model has coordinates beyond {LARGEST:g} (the GPU computes in float32)")
    try:
        with np.errstate(all="ignore"):
            mesh.process()                                  # merge vertices: smooth normals
            faces = np.asarray(mesh.faces, dtype=np.int64)
            verts = np.asarray(mesh.vertices, dtype=np.float64)
            normals = np.asarray(mesh.vertex_normals, dtype=np.float64)
    except Exception as e:  # noqa: BLE001
        raise ModelError(f"{p}: cannot load the model: {one_line(str(e) or type(e).__name__)}") from None
    if len(faces) == 0:
        raise ModelError(f"{p}: the model has no triangles")
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    ok = np.isfinite(length) & (length > 0)
    normals = np.where(ok, normals / np.where(ok, length, 1.0), [0.0, 1.0, 0.0])
    return Mesh(verts.astype(np.float32), normals.astype(np.float32), faces.reshape(-1).astype(np.uint32))


def _resolver(p: Path):
    """Files a model refers to (glTF buffers, OBJ materials): inside its folder, regular
    files within the size limit only (never a pipe, a device or /dev/zero)."""
    from trimesh.resolvers import FilePathResolver

    class Guarded(FilePathResolver):
        def get(self, name: str):
            path = None
            for candidate in (name.strip(), name.strip().lstrip("/"), Path(name).name):
                try:
                    path = Path(self.absolute(candidate))
                except ValueError:
                    continue
                if os.path.lexists(path):
                    break
            if path is None:
                raise ValueError(f"it refers to {one_line(name)!r}, outside the model's folder")
            try:
                return read_limited(path, MAX_BYTES, "model's file")
            except TooLarge as e:
                raise ValueError(str(e)) from None
            except OSError as e:
                raise FileNotFoundError(f"{name}: {e.strerror or e}") from None

    return Guarded(str(p.resolve().parent))
