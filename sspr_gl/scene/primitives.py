"""The primitive shapes a scene file can name, built with trimesh.creation.

Every primitive stands along +y (trimesh builds its round shapes along z) and is centred on its
bounding box, so `position` in a scene file is the primitive's centre.

A primitive has at most MAX_TRIANGLES triangles: its count follows from its integer keys
(`subdivisions`, `sections`) before anything is built, so a key that asks for millions of
triangles is refused at once instead of filling the memory first.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import trimesh

MAX_TRIANGLES = 1_000_000
Z_TO_Y = trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0])


def _along_y(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    return mesh.apply_transform(Z_TO_Y)


@dataclass(frozen=True)
class Shape:
    build: Callable[..., trimesh.Trimesh]
    defaults: dict                          # key -> default; an int default makes an integer key
    minimums: dict[str, int]                # the least value of each integer key that makes a solid
    triangles: Callable[..., int]           # the count, from the same keys, before building


SHAPES = {
    "box": Shape(lambda size: trimesh.creation.box(extents=size), {"size": (1.0, 1.0, 1.0)}, {},
                 lambda size: 12),
    "sphere": Shape(lambda radius, subdivisions: trimesh.creation.icosphere(subdivisions, radius),
                    {"radius": 0.5, "subdivisions": 3}, {"subdivisions": 0},
                    lambda radius, subdivisions: 20 * 4 ** subdivisions),
    "cylinder": Shape(lambda radius, height, sections: _along_y(trimesh.creation.cylinder(radius, height,
                                                                                        sections=sections)),
                      {"radius": 0.5, "height": 1.0, "sections": 48}, {"sections": 3},
                      lambda radius, height, sections: 4 * sections),
    # `height` is the whole capsule, caps included (trimesh's is between the cap centres).
    "capsule": Shape(lambda radius, height: _along_y(trimesh.creation.capsule(max(height - 2 * radius, 0.0), radius)),
                     {"radius": 0.25, "height": 1.0}, {}, lambda radius, height: 4096),
    "cone": Shape(lambda radius, height, sections: _along_y(trimesh.creation.cone(radius, height, sections=sections)),
                  {"radius": 0.5, "height": 1.0, "sections": 48}, {"sections": 3},
                  lambda radius, height, sections: 2 * sections),
    # The tube has half as many sections round it as the ring has along it; 6 make a tube of 3.
    "torus": Shape(lambda major_radius, minor_radius, sections:
                   _along_y(trimesh.creation.torus(major_radius, minor_radius, sections, sections // 2)),
                   {"major_radius": 0.5, "minor_radius": 0.15, "sections": 64}, {"sections": 6},
                   lambda major_radius, minor_radius, sections: 2 * sections * (sections // 2)),
}


def build(shape: str, args: dict) -> trimesh.Trimesh | None:
    """The primitive, centred on its bounds; the caller has checked `args` (see the loader). None
    where it is too small for float precision to keep a triangle of it (trimesh merges the
    vertices of a cone of radius 1e-8, and divides by zero on a sphere of 1e-20)."""
    with np.errstate(all="ignore"):  # such a primitive is refused, not warned about
        mesh = SHAPES[shape].build(**args)
    if len(mesh.faces) == 0 or not np.isfinite(mesh.vertices).all():
        return None
    return mesh.apply_translation(-mesh.bounds.mean(axis=0))
