"""Files: size-limited reads and the one atomic writer, preset files, PNG images, users'
models (glTF/GLB and OBJ, our own numpy readers), glTF structure checks, KHR_lights_punctual
lights in and out, the photometric conversions and export fit, and where the shipped
shaders and presets live. Reading and writing a format stays apart from the scene it
fills (as Blender's io_scene_gltf2 does).

May import: ``lighteditor.scene``. Never ``gpu``, ``reference``, ``editor`` or the doors
above them; ``gpu`` and ``reference`` import this package to read models.
"""
