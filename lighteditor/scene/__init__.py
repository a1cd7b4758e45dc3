"""The scene as data and its format: lights, material and camera (plain dataclasses with
units in their docstrings, no GPU state), the lighting model's shared definitions
(``lighting``), the Ogre attenuation table, colour temperature, camera matrices, the
built-in scenes' geometry, anti-aliasing sample positions, and the preset JSON format
(versions 1 and 2, parsed from and written to text; files are ``lighteditor.io``'s).

May import: nothing of lighteditor's outside this package (numpy and pyrr only). Every
other package imports this one.
"""
