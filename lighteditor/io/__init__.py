"""Files. One subpackage per format: ``gltf/`` (glTF and GLB), ``usd/`` (USD stages),
``obj/`` (Wavefront OBJ), ``ies/`` (IES LM-63 profiles). Here, what several formats share:
size-limited reads (``reads``) and the one atomic writer (``writes``), preset files
(``preset_files``), PNG and EXR images (``images``, ``exr``), one mesh of a model file of any
format (``models``, ``mesh_common``), a mesh's surface beyond its base colour (``surface``,
``surface_table``, ``texels``), the photometric conversions and export fit (``photometry``)
and where the shipped shaders and presets live (``resources``). Reading and writing a format
stays apart from the scene it fills (as Blender's io_scene_gltf2 does).

May import: ``lighteditor.scene``. Never ``gpu``, ``reference``, ``editor`` or the doors
above them; ``gpu`` and ``reference`` import this package to read models.
"""
