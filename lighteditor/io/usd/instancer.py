"""A ``UsdGeom.PointInstancer``'s prototypes at its instances: ``protoIndices`` choosing the
prototype, ``positions``, ``orientations`` (or ``orientationsf``), ``scales`` and the
prototype's own root transform composed by USD (``ComputeInstanceTransformsAtTime``),
``inactiveIds`` (its mask) and ``invisibleIds`` (by ``ids`` where authored, else by index)
left out. Each prim drawn under a prototype comes with its transform relative to the
prototype's root, so io/usd/mesh.py places its triangles once per instance (the glTF
reader's instancing path, io/gltf/instances.place)."""

from __future__ import annotations

from collections import Counter

import numpy as np

from .stage import matrix, pxr

__all__ = ["instances"]


def instances(inst, cache, notes: list[str], skipped: Counter) -> list[tuple]:
    """[(prim, matrices (K, 4, 4) from its space to the instancer's)] for every prim to draw
    under every prototype with instances; what cannot be drawn goes to ``notes``."""
    Usd, UsdGeom, *_ = pxr()
    where = str(inst.GetPath())
    t = Usd.TimeCode.Default()
    protos = inst.GetPrototypesRel().GetTargets()
    idx = inst.GetProtoIndicesAttr().Get(t)
    if not protos or idx is None or not len(idx):
        return []
    idx = np.asarray(idx, np.int64)
    xf = inst.ComputeInstanceTransformsAtTime(t, t, UsdGeom.PointInstancer.IncludeProtoXform,
                                              UsdGeom.PointInstancer.IgnoreMask)
    if xf is None or len(xf) != len(idx):
        notes.append(f"{where}: its positions, orientations or scales do not match its {len(idx)} "
                     "protoIndices: not drawn")
        return []
    mats = np.stack([matrix(m) for m in xf])
    keep = (idx >= 0) & (idx < len(protos))
    if not keep.all():
        notes.append(f"{where}: {int((~keep).sum())} protoIndices name no prototype (of {len(protos)}): "
                     "those instances not drawn")
    mask = inst.ComputeMaskAtTime(t)
    if mask is not None and len(mask) == len(idx):
        keep &= np.asarray(mask, bool)
    hidden = inst.GetInvisibleIdsAttr().Get(t)
    if hidden is not None and len(hidden):
        ids = inst.GetIdsAttr().Get(t)
        ids = np.arange(len(idx)) if ids is None or len(ids) != len(idx) else np.asarray(ids, np.int64)
        keep &= ~np.isin(ids, np.asarray(hidden, np.int64))
    stage = inst.GetPrim().GetStage()
    out = []
    for j, path in enumerate(protos):
        chosen = keep & (idx == j)
        root = stage.GetPrimAtPath(path)
        if not chosen.any() or not root:
            continue
        it = iter(Usd.PrimRange(root, Usd.TraverseInstanceProxies(Usd.PrimDefaultPredicate)))
        for prim in it:
            if not prim.IsA(UsdGeom.Imageable):
                continue
            img = UsdGeom.Imageable(prim)
            if img.GetVisibilityAttr().Get() == UsdGeom.Tokens.invisible or \
                    str(img.GetPurposeAttr().Get()) not in ("default", "render"):
                it.PruneChildren()
                continue
            if prim.IsA(UsdGeom.PointInstancer):
                skipped["PointInstancer inside a prototype"] += 1
                it.PruneChildren()
                continue
            if not prim.IsA(UsdGeom.Gprim):
                continue
            rel, _ = cache.ComputeRelativeTransform(prim, root)
            out.append((prim, mats[chosen] @ matrix(rel)))
    return out
