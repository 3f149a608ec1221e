"""Makes the arched walls of scenes/arcade.toml, in scenes/meshes/:

    arcade.ply        the walls above the columns, with round-arched openings
    arcade_rings.ply  the archivolts round the openings (a second file for a second colour)

    .venv/bin/python scenes/make_arcade.py

Primitives cannot cut a round opening, so each wall is a 2D triangulation (x along the wall, y up)
extruded through its thickness; numpy and trimesh only (shapely, which trimesh's polygon
extrusion needs, is no dependency of the project). The meshes are in world units and placement,
so arcade.toml puts them at the origin; its columns stand under the springs: every BAY along each
arcade from START. Deterministic: no randomness, and a rerun writes the same bytes.
"""

from pathlib import Path

import numpy as np
import trimesh

BAY = 1.6          # column spacing, centre to centre
RADIUS = 0.65      # arch opening radius: leaves a 0.3 ledge over each column for its capital
SPRING = 2.6       # height the arches spring from (top of the capitals)
TOP = 3.7          # top of the wall (the cornice sits on it)
THICK = 0.3        # wall thickness
END = 0.15         # how far a wall runs on past its last column centre: as over an inner column
STEPS = 64         # segments per quarter circle: the arches stay round close up and in the mirror
RING_IN, RING_OUT, RING_PROUD = 0.015, 0.12, 0.03  # archivolt: into the opening, up the wall, out of it

START = (-5.6, -4.0)  # the shared corner column (x, z)
ARCADES = [           # (bays, direction the arcade runs in): the back one along +x, the left wing along +z
    (7, "x"),
    (4, "z"),
]


def quarter(radius_out, half_width=None):
    """Inner and outer points of one quarter, angles 0 .. pi/2 from the arch centre: the inner on
    the arch, the outer on the bay's rectangle (half_width wide, up to TOP) or on a circle of
    radius_out. A rectangle's corner gets a ray of its own so that each strip between two rays
    ends on one straight edge."""
    angles = np.linspace(0.0, np.pi / 2, STEPS + 1)
    if half_width is not None:
        angles = np.unique(np.append(angles, np.arctan2(TOP - SPRING, half_width)))
        with np.errstate(divide="ignore"):
            reach = np.minimum(half_width / np.abs(np.cos(angles)), (TOP - SPRING) / np.sin(angles))
    else:
        reach = np.full_like(angles, radius_out)
    ray = np.column_stack([np.cos(angles), np.sin(angles)])
    return ray, reach[:, None] * ray


def band(centre_x, inner_radius, right, left):
    """The quads between the arch and its outline, angle 0 to pi; `right` and `left` are
    quarter()'s (unit rays, outer points). The left quarter is the right one mirrored, so that
    two neighbouring bays share the points of their common edge exactly."""
    (ray_r, out_r), (ray_l, out_l) = right, left
    mirror = np.array([-1.0, 1.0])
    rays = np.vstack([ray_r, (ray_l * mirror)[::-1][1:]])  # [1:]: pi/2 is in both quarters
    outer = np.vstack([out_r, (out_l * mirror)[::-1][1:]])
    vertices = np.vstack([inner_radius * rays, outer]) + [centre_x, SPRING]
    n = len(rays)
    j = np.arange(n - 1)
    faces = np.vstack([np.column_stack([j, n + j, n + j + 1]), np.column_stack([j, n + j + 1, j + 1])])
    return vertices, faces


def merged(parts):
    """One 2D triangulation from several, with coincident points made one vertex, so that the
    extrusion walls only the outline and not the seams between bays."""
    vertices = np.vstack([v for v, _ in parts])
    offsets = np.cumsum([0] + [len(v) for v, _ in parts[:-1]])
    faces = np.vstack([f + o for (_, f), o in zip(parts, offsets, strict=True)])
    _, first, inverse = np.unique(np.round(vertices, 9), axis=0, return_index=True, return_inverse=True)
    return vertices[first], inverse.reshape(-1)[faces]


def extruded(vertices, faces, depth):
    """The triangulation made a solid `depth` thick, centred on the plane z = 0."""
    mesh = trimesh.creation.extrude_triangulation(vertices, faces, depth)
    return mesh.apply_translation([0.0, 0.0, -depth / 2])


def placed(mesh, direction):
    """Local x along the arcade, from the corner column; the wing is turned so that x runs to +z."""
    if direction == "z":
        mesh.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, [0, 1, 0]))
    return mesh.apply_translation([START[0], 0.0, START[1]])


def arcade(bays, direction):
    walls, rings = [], []
    for k in range(bays):
        left = BAY / 2 + (END if k == 0 else 0.0)
        right = BAY / 2 + (END if k == bays - 1 else 0.0)
        centre = (k + 0.5) * BAY
        walls.append(band(centre, RADIUS, quarter(None, right), quarter(None, left)))
        ring = quarter(RADIUS + RING_OUT)
        rings.append(extruded(*band(centre, RADIUS - RING_IN, ring, ring), THICK + 2 * RING_PROUD))
    wall = extruded(*merged(walls), THICK)
    return placed(wall, direction), placed(trimesh.util.concatenate(rings), direction)


def main():
    here = Path(__file__).resolve().parent / "meshes"
    built = [arcade(bays, direction) for bays, direction in ARCADES]
    for name, parts in (("arcade.ply", [w for w, _ in built]), ("arcade_rings.ply", [r for _, r in built])):
        mesh = trimesh.util.concatenate(parts)
        assert mesh.is_winding_consistent and mesh.volume > 0, name  # outward faces: lit as seen
        assert mesh.bounds[0][1] >= SPRING - 1e-9, name               # all of it above the capitals
        mesh.export(here / name, encoding="binary")
        print(f"{name}: {len(mesh.faces)} triangles, bounds {np.round(mesh.bounds, 3).tolist()}")


if __name__ == "__main__":
    main()
