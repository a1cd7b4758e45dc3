"""A glTF scene's instances, computed for all nodes at once: every node's world matrix
(local matrices built in one go from ``matrix`` or T * R * S, then one batched product per
depth of the hierarchy), the nodes grouped by the mesh they draw, each node's
``EXT_mesh_gpu_instancing`` transforms, and a mesh's vertices placed at all of its
instances with one matrix product (positions by the world matrix, normals by its inverse
transpose, tangents by the matrix with their handedness flipped where it mirrors, the
winding reversed there). No Python work per node beyond reading its JSON."""

from __future__ import annotations

import numpy as np

from ..mesh_common import FormatError

__all__ = ["mesh_instances", "node_worlds", "place", "trs_matrices"]

GPU_INSTANCING = "EXT_mesh_gpu_instancing"


def trs_matrices(t: np.ndarray, q: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(K, 4, 4) T * R * S (column vectors) of translations (K, 3), quaternions (K, 4: x y z
    w, normalised here; a zero one is the identity) and scales (K, 3), built element by
    element (what the products give, exactly)."""
    n = np.sqrt(np.einsum("ij,ij->i", q, q))
    n = np.where(n > 0, n, 1.0)
    x, y, z, w = (q / n[:, None]).T
    r = np.empty((len(q), 3, 3))
    r[:, 0] = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], 1)
    r[:, 1] = np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], 1)
    r[:, 2] = np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], 1)
    out = np.zeros((len(q), 4, 4))
    out[:, :3, :3] = r * s[:, None, :]
    out[:, :3, 3] = t
    out[:, 3, 3] = 1.0
    return out


def _locals(nodes: list) -> np.ndarray:
    """(K, 4, 4) local matrices of ``nodes`` (dicts, checked by gltf/check: TRS lists of
    numbers), each field gathered for all nodes and converted once."""
    k = len(nodes)
    fields = {}
    for key, width, default in (("translation", 3, 0.0), ("rotation", 4, 0.0), ("scale", 3, 1.0)):
        vals = [node.get(key) for node in nodes]
        out = np.full((k, width), default)
        at = [j for j, v in enumerate(vals) if v is not None]
        if at:
            out[at] = np.array([vals[j] for j in at], dtype=np.float64)
        fields[key] = out
    q = fields["rotation"]
    q[[j for j, node in enumerate(nodes) if node.get("rotation") is None], 3] = 1.0
    with np.errstate(all="ignore"):
        world = trs_matrices(fields["translation"], q, fields["scale"])
    for j, node in enumerate(nodes):
        if node.get("matrix") is not None:
            world[j] = np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T
    return world


def node_worlds(doc: dict) -> tuple[list[int], np.ndarray]:
    """(node indices of the default scene depth first in file order, their world matrices
    (K, 4, 4)); a matrix that is not finite is a FormatError naming the first such node."""
    nodes = doc.get("nodes") or []
    scenes = doc.get("scenes") or []
    if scenes:
        roots = scenes[doc.get("scene", 0)].get("nodes") or []
    else:
        children = {c for n in nodes for c in (n.get("children") or [])}
        roots = [i for i in range(len(nodes)) if i not in children]
    if not any(nodes[r].get("children") for r in roots):     # a flat scene: every node a root
        order, parent, depth = list(roots), [-1] * len(roots), [0] * len(roots)
    else:
        order, parent, depth = [], [], []
        stack = [(r, -1, 0) for r in reversed(roots)]
        while stack:
            i, p, d = stack.pop()
            at = len(order)
            order.append(i)
            parent.append(p)
            depth.append(d)
            stack.extend((c, at, d + 1) for c in reversed(nodes[i].get("children") or []))
    world = _locals([nodes[i] for i in order])
    parent_a, depth_a = np.asarray(parent, dtype=np.int64), np.asarray(depth, dtype=np.int64)
    with np.errstate(all="ignore"):
        for d in range(1, int(depth_a.max(initial=0)) + 1):
            at = np.flatnonzero(depth_a == d)
            world[at] = world[parent_a[at]] @ world[at]
    bad = ~np.isfinite(world).all(axis=(1, 2))
    if bad.any():
        i = order[int(np.argmax(bad))]
        raise FormatError(f"nodes[{i}]: its transform is not finite (its matrix, translation, rotation or scale, "
                          "or its parents')")
    return order, world


def mesh_instances(doc: dict, read_accessor) -> list[tuple[int, np.ndarray, int]]:
    """(mesh index, world matrices (K, 4, 4) of its instances, the first node that draws it)
    in the order meshes first appear: the nodes that draw it, and each node's EXT_mesh_gpu_instancing transforms
    (``read_accessor(index, path)``: float64 (count, width)) applied under the node's."""
    order, world = node_worlds(doc)
    nodes = doc.get("nodes") or []
    groups: dict = {}                    # mesh -> [visits drawing it plainly], [instanced matrices], node
    for at, i in enumerate(order):
        node = nodes[i]
        mesh = node.get("mesh")
        if mesh is None:
            continue
        plain, instanced, _ = groups.setdefault(mesh, ([], [], i))
        ext = node.get("extensions")
        ext = ext.get(GPU_INSTANCING) if isinstance(ext, dict) else None
        if isinstance(ext, dict) and isinstance(ext.get("attributes"), dict):
            w = world[at] @ _instancing(ext["attributes"], read_accessor, f"nodes[{i}].extensions.{GPU_INSTANCING}")
            if not np.isfinite(w).all():
                raise FormatError(f"nodes[{i}].extensions.{GPU_INSTANCING}: an instance's transform is not finite")
            instanced.append(w)
        else:
            plain.append(at)
    return [(m, np.concatenate([world[np.asarray(plain, dtype=np.int64)], *instanced]), first)
            for m, (plain, instanced, first) in groups.items()]


def _instancing(attrs: dict, read_accessor, path: str) -> np.ndarray:
    """(N, 4, 4) T * R * S of EXT_mesh_gpu_instancing's TRANSLATION, ROTATION, SCALE."""
    got = {}
    for name, width in (("TRANSLATION", 3), ("ROTATION", 4), ("SCALE", 3)):
        if name in attrs:
            a = read_accessor(attrs[name], f"{path}.attributes.{name}")
            if a.shape[1] != width:
                raise FormatError(f"{path}.attributes.{name}: must have {width} components")
            got[name] = a.astype(np.float64)
    if not got:
        raise FormatError(f"{path}.attributes: no TRANSLATION, ROTATION or SCALE")
    counts = {len(a) for a in got.values()}
    if len(counts) != 1:
        raise FormatError(f"{path}.attributes: their counts differ ({', '.join(str(c) for c in sorted(counts))})")
    n = counts.pop()
    q = got.get("ROTATION", np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)))
    with np.errstate(all="ignore"):
        return trs_matrices(got.get("TRANSLATION", np.zeros((n, 3))), q, got.get("SCALE", np.ones((n, 3))))


def place(pos, nrm, tri, tangents, worlds: np.ndarray):
    """The mesh (local positions, normals, triangles, tangents (n, 4) or None) at each of
    ``worlds`` whose matrix is not singular, one block of vertices and faces per instance:
    (positions, normals, triangles, tangents, kept (K,) bool)."""
    lin, t = worlds[:, :3, :3], worlds[:, :3, 3]
    det = np.linalg.det(lin)
    keep = det != 0.0                           # a scale of 0 (hidden): nothing to draw
    lin, t, det = lin[keep], t[keep], det[keep]
    k, n = len(lin), len(pos)
    if k == 0:
        return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3), np.int64), None, keep
    if k == 1:                                  # (as one node was always placed)
        normal = np.linalg.pinv(lin).transpose(0, 2, 1)
        P = pos @ lin[0].T + t[0]
        N = nrm @ normal[0].T
        T = None if tangents is None else tangents[:, :3] @ lin[0].T
    else:
        with np.errstate(all="ignore"):         # (not singular: det != 0)
            normal = np.linalg.inv(lin).transpose(0, 2, 1)
        P = (np.matmul(pos[None], lin.transpose(0, 2, 1)) + t[:, None, :]).reshape(-1, 3)
        N = np.matmul(nrm[None], normal.transpose(0, 2, 1)).reshape(-1, 3)
        T = None if tangents is None else np.matmul(tangents[None, :, :3], lin.transpose(0, 2, 1)).reshape(-1, 3)
    flip = det < 0
    faces = np.where(flip[:, None, None], tri[None, :, ::-1], tri[None]) + (np.arange(k) * n)[:, None, None]
    if T is not None:
        w = np.where(tangents[None, :, 3] < 0.0, -1.0, 1.0) * np.where(flip, -1.0, 1.0)[:, None]
        T = np.concatenate([T, w.reshape(-1, 1)], axis=1)
    return P, N, faces.reshape(-1, 3), T, keep
