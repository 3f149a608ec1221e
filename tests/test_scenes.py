"""Scene files: the shipped ones load as documented, primitives stand where the file puts them,
the plane follows its target."""

import numpy as np
import pytest
import trimesh
from PIL import Image

from sspr_gl import resources
from sspr_gl.scene import load_scene


def test_shipped_scenes_load_with_what_they_promise():
    assert {"default", "hall", "dense"} <= set(resources.shipped_scene_names())
    assert load_scene("dense").triangle_count >= 200_000
    assert load_scene(None).path.name == "default.toml"
    default = load_scene("default")
    assert any(obj.name == "vase" for obj in default.objects)  # a mesh file, loaded through trimesh


SHAPES_SCENE = """
    [camera]
    position = [0, 2, 8]
    target = [0, 0, 0]
    [light]
    direction = [0, -1, 0]
    [[objects]]
    name = "box"
    shape = "box"
    size = [2, 1, 0.5]
    position = [1, 0.5, 0]
    rotation = [0, 90, 0]
    [[objects]]
    name = "pillar"
    shape = "cylinder"
    radius = 0.25
    height = 3
    position = [-1, 1.5, 0]
    [[objects]]
    name = "pill"
    shape = "capsule"
    radius = 0.2
    height = 1
    position = [0, 2, 0]
    scale = 2
    [[objects]]
    name = "ring"
    shape = "torus"
    major_radius = 1
    minor_radius = 0.1
    position = [0, 0.1, 2]
    [[objects]]
    name = "spike"
    shape = "cone"
    radius = 0.5
    height = 2
    [[objects]]
    name = "ball"
    shape = "sphere"
    radius = 0.5
    position = [3, 0.5, 0]
"""


def test_primitives_stand_along_y_centred_on_their_position(write_scene):
    scene = load_scene(write_scene(SHAPES_SCENE))
    bounds = {obj.name: obj.mesh.bounds for obj in scene.objects}
    # The 2 x 1 x 0.5 box turned 90 degrees about y is 0.5 x 1 x 2.
    assert np.allclose(bounds["box"], [[0.75, 0.0, -1.0], [1.25, 1.0, 1.0]], atol=1e-9)
    assert np.allclose(bounds["pillar"], [[-1.25, 0.0, -0.25], [-0.75, 3.0, 0.25]], atol=1e-2)
    assert np.allclose(bounds["pill"][:, 1], [1.0, 3.0], atol=1e-9)  # height 1 caps included, scaled by 2
    assert np.allclose(bounds["ring"][:, 1], [0.0, 0.2], atol=1e-9)  # lies flat
    assert np.allclose(bounds["spike"][:, 1], [-1.0, 1.0], atol=1e-9)
    assert np.allclose(bounds["ball"], [[2.5, 0.0, -0.5], [3.5, 1.0, 0.5]], atol=1e-2)


def test_plane_follows_the_target_base_plus_offset(write_scene):
    scene = load_scene(write_scene(SHAPES_SCENE + '\n[sspr]\nfollow_target = "pill"\nfollow_offset = 0.5\n'))
    assert scene.plane_height(scene.params) == pytest.approx(1.5)
    assert scene.plane_height(scene.params.replace(follow_target=None)) == pytest.approx(0.5)


def test_mesh_files_load_relative_to_the_scene(write_scene, tmp_path):
    (tmp_path / "meshes").mkdir()
    trimesh.creation.box(extents=[1, 2, 1]).export(tmp_path / "meshes" / "block.ply")
    (tmp_path / "textures").mkdir()
    Image.new("RGB", (8, 8)).save(tmp_path / "textures" / "mine.png")
    scene = load_scene(write_scene("""
        [camera]
        position = [0, 2, 8]
        target = [0, 0, 0]
        [light]
        direction = [0, -1, 0]
        [floor]
        noise_texture = "textures/mine.png"
        [[objects]]
        name = "block"
        mesh = "meshes/block.ply"
        position = [0, 1, 0]
        """))
    assert np.allclose(scene.objects[0].mesh.bounds[:, 1], [0.0, 2.0])  # a mesh file keeps its own origin
    assert scene.params.noise_texture == str(tmp_path / "textures" / "mine.png")
