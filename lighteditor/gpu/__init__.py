"""Everything that talks to moderngl. (Named ``gpu``, not ``render``: ``lighteditor.render``
is the public function that renders an image, and a subpackage would shadow it.)

``renderer`` conducts a frame (prepare, draw, read back) and calls one module per concern:
``context`` (GL contexts), ``programs`` (shader source, includes, compiling), ``geometry``
(the scene's GPU geometry and textures), ``packing`` (lights to std140 arrays; no GL),
``uploads`` (lights and light lists on the GPU), ``culling`` (error-bounded light lists; no
GL), ``shadows`` and ``bvh`` (the occluders and the model's hierarchy), ``relight``
(incremental relighting), ``passes`` (accumulation and encoding) and ``seed`` (the seed
design's baseline).

May import: ``lighteditor.scene`` and ``lighteditor.io``. Never ``reference`` (the check
must not share the code it checks), ``editor`` or the doors above.
"""
