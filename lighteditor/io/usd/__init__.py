"""USD stages through Pixar's usd-core (optional: ``pip install 'lighteditor[usd]'``): the
bindings, a stage opened and its axes turned to ours (``stage``), its meshes (``mesh``), its
UsdLux lights read (``lights``), a stage opened whole (``scene``) and our lights written as a
layer (``layer``).

May import: ``lighteditor.scene``, what the formats share in ``lighteditor.io``, ``io.ies``
(ShapingAPI profiles), and from ``io.gltf`` what a USD stage reuses: the instance placement,
the metallic-roughness to Phong mapping and the finishing of a scene opened whole (framing,
the default lights). Never ``gpu``, ``reference`` or above.
"""
