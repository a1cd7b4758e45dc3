"""IES LM-63 photometric files: the reader (``lm63``: a luminaire's candela per direction), a
preset's profiles found and read once (``lights``) and how profiled lights go through glTF and
USD (``interop``).

May import: ``lighteditor.scene`` and what the formats share in ``lighteditor.io``. Never
``gpu``, ``reference`` or above.
"""
