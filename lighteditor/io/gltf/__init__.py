"""glTF 2.0 (.gltf, .glb): the structure checks (``check``), a model's meshes (``mesh``: every
node's world matrix and each mesh's instances in ``instances``, its materials beyond the base
colour in ``surface``), KHR_lights_punctual lights in and out (``lights``), a scene opened whole
(``scene``: model, camera, lights) and lights written back into a copy of the user's file
(``into``).

May import: ``lighteditor.scene`` and what the formats share in ``lighteditor.io``
(``reads``, ``writes``, ``models``, ``mesh_common``, ``surface``, ``photometry``) and
``io.ies`` (a profiled light's glTF form). Never ``gpu``, ``reference`` or above.
"""
