"""The built-in scenes as plain geometry (numpy only): what the renderer draws and the
float64 reference ray-casts, from one description.

World units, +y up. The floor is the square y = 0, |x|, |z| <= ``floor_half``, normal +y.
Boxes are axis-aligned cubes (drawn as 12 flat triangles, exactly the box). Spheres are
drawn as ray-cast impostors (exact spheres: the outline, the normal and the depth of each
fragment come from the ray-sphere intersection), so the reference's analytic spheres are
what is drawn.

Occluder ids, shared by the shader (``u_self``) and the reference: the floor is 0,
box k is 1 + k, sphere k is 1 + len(boxes) + k, the user's model is ``MODEL_ID``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

FLOOR_ID = 0
MODEL_ID = 255


@dataclass(frozen=True)
class Box:
    centre: tuple[float, float, float]
    size: float                     # edge length (a cube)

    @property
    def lo(self) -> tuple[float, float, float]:
        return tuple(c - 0.5 * self.size for c in self.centre)

    @property
    def hi(self) -> tuple[float, float, float]:
        return tuple(c + 0.5 * self.size for c in self.centre)


@dataclass(frozen=True)
class Sphere:
    centre: tuple[float, float, float]
    radius: float


@dataclass(frozen=True)
class BuiltinScene:
    name: str
    floor_half: float                      # the floor square's half size
    grid: int                              # floor patches per side for culling
    boxes: tuple[Box, ...] = field(default_factory=tuple)
    spheres: tuple[Sphere, ...] = field(default_factory=tuple)

    def box_id(self, k: int) -> int:
        return 1 + k

    def sphere_id(self, k: int) -> int:
        return 1 + len(self.boxes) + k


BUILTIN = {
    "plane": BuiltinScene("plane", 50.0, 32),
    "showcase": BuiltinScene(
        "showcase", 20.0, 16,
        boxes=(Box((-3.0, 0.75, -1.0), 1.5), Box((3.5, 0.5, 1.5), 1.0), Box((0.5, 1.0, -4.0), 2.0)),
        spheres=(Sphere((0.0, 1.0, 0.0), 1.0), Sphere((-1.5, 0.5, 3.0), 0.5), Sphere((4.0, 0.8, -2.5), 0.8)),
    ),
}
