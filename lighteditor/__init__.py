"""lighteditor: a desktop light editor over an exact forward Phong renderer."""

__version__ = "0.1.0"
