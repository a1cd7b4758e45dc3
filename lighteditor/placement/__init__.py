"""Placing lights by their effect: ``picking`` casts a ray from a pixel against what is drawn
(the built-in scenes' floor, boxes and spheres analytically, a model's triangles through
its BVH) in float64, giving the world point and the surface normal; ``tools`` moves or aims
one light from picked points (Target, Specular, Diffuse, Shadow), each a few lines of
vector maths. The editor's tools and the Python API (``lighteditor.place_light``) call
the same code.

May import: ``lighteditor.scene``, ``lighteditor.io`` (the model file) and
``lighteditor.gpu.bvh`` (its hierarchy: numpy only, no GL). Never ``reference``, ``editor``
or the doors above.
"""
