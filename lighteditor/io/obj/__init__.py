"""Wavefront OBJ: the whole file's records at numpy speed (``scan``), line by line where it
cannot, and the mesh built from them (``mesh``: faces, normals as written or smoothed, ``usemtl`` materials).

May import: ``lighteditor.scene`` and what the formats share in ``lighteditor.io``. Never
``gpu``, ``reference`` or above.
"""
