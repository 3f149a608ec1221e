"""The primitive shapes a scene file can name, built with trimesh.creation.

Every primitive stands along +y (trimesh builds its round shapes along z) and is centred on its
bounding box, so `position` in a scene file is the primitive's centre.
"""

import numpy as np
import trimesh

Z_TO_Y = trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0])


def _along_y(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    return mesh.apply_transform(Z_TO_Y)


# shape name -> (builder, {key: default}); the loader checks each key's value is a positive number
# (an integer where the default is an integer) before calling the builder.
SHAPES = {
    "box": (lambda size: trimesh.creation.box(extents=size), {"size": (1.0, 1.0, 1.0)}),
    "sphere": (lambda radius, subdivisions: trimesh.creation.icosphere(subdivisions, radius),
               {"radius": 0.5, "subdivisions": 3}),
    "cylinder": (lambda radius, height, sections: _along_y(trimesh.creation.cylinder(radius, height, sections=sections)),
                 {"radius": 0.5, "height": 1.0, "sections": 48}),
    # `height` is the whole capsule, caps included (trimesh's is between the cap centres).
    "capsule": (lambda radius, height: _along_y(trimesh.creation.capsule(max(height - 2 * radius, 0.0), radius)),
                {"radius": 0.25, "height": 1.0}),
    "cone": (lambda radius, height, sections: _along_y(trimesh.creation.cone(radius, height, sections=sections)),
             {"radius": 0.5, "height": 1.0, "sections": 48}),
    "torus": (lambda major_radius, minor_radius, sections:
              _along_y(trimesh.creation.torus(major_radius, minor_radius, sections, sections // 2)),
              {"major_radius": 0.5, "minor_radius": 0.15, "sections": 64}),
}


def build(shape: str, args: dict) -> trimesh.Trimesh:
    builder, _ = SHAPES[shape]
    mesh = builder(**args)
    return mesh.apply_translation(-mesh.bounds.mean(axis=0))
