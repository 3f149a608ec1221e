"""Drawing a frame creates no GPU object: only a change of size or RT size re-makes targets."""

import pytest
from support import record_gpu_objects

from sspr_gl.frame import Renderer
from sspr_gl.params import SPECS
from sspr_gl.scene import load_scene


@pytest.fixture
def creations(ctx, monkeypatch):
    """Counts every GPU object made through the context."""
    made = []
    record_gpu_objects(ctx, monkeypatch, lambda name, _: made.append(name))
    return made


def test_frames_make_no_gpu_objects(ctx, creations):
    renderer = Renderer(ctx, load_scene("default"))  # its own: it counts the shader variants it compiles
    params = renderer.scene.params.replace(rt_scale=2)
    renderer.draw((64, 48), params)
    creations.clear()
    renderer.draw((64, 48), params)
    renderer.draw((64, 48), params.replace(fade_vertical=0.5, follow_offset=0.1))
    assert creations == []

    # The SSPR's projection, reflection, written tiles and three lists at the new RT size, and
    # Sources, Project (its two dispatches' variants) and Resolve compiled for the RT scale's sample
    # stride (glsl/screen.glsl) ...
    renderer.draw((64, 48), params.replace(rt_scale=4))
    assert sorted(creations) == ["buffer"] * 3 + ["compute_shader"] * 4 + ["texture"] * 2 + ["texture_array"]
    creations.clear()
    renderer.draw((80, 48), params.replace(rt_scale=4))  # ... which serve every size the scale divides
    assert sorted(creations) == ["buffer"] * 3 + ["depth_texture", "framebuffer"] + ["texture"] * 3 + [
        "texture_array"]
    creations.clear()
    renderer.draw((64, 48), params)  # and the first RT scale's shaders are still there
    assert "compute_shader" not in creations


@pytest.mark.parametrize("change, made", [
    # Project's and Pick's two dispatches and Shown (which read the projection buffer); the three
    # lists, the walk's reach Project keeps for Pick, the reflection, the written tiles, two layers
    ({"encoding": "exact"}, ["buffer"] * 3 + ["compute_shader"] * 5 + ["texture"] * 3 + ["texture_array"]),
    ({"projection_buffer": "ssbo"}, ["buffer"] * 4 + ["compute_shader"] * 3 + ["texture"] * 2),
    # Project's two dispatches with the LR stretch compiled in (it is off by default)
    ({"lr_stretch_intensity": 1.0}, ["compute_shader"] * 2),
])
def test_an_sspr_variant_compiles_and_allocates_once(ctx, creations, change, made):
    """Its shaders once, its layout of the projection buffer (and only that) when it is chosen."""
    renderer = Renderer(ctx, load_scene("hall"))  # its own: no other test has compiled its variants
    params = renderer.scene.params.replace(method="sspr", **change)
    renderer.draw((64, 48), params.replace(**{key: SPECS[key].default for key in change}))
    creations.clear()
    renderer.draw((64, 48), params)
    assert sorted(creations) == made
    creations.clear()
    renderer.draw((64, 48), params.replace(fade_horizontal=0.0))
    assert creations == []


def test_each_method_allocates_once_on_first_use(renderers, creations):
    renderer = renderers("hall")
    for method in ("planar", "ssr"):
        params = renderer.scene.params.replace(method=method)
        renderer.draw((64, 48), params)
        creations.clear()
        renderer.draw((64, 48), params)
        renderer.draw((64, 48), params.replace(follow_offset=0.1))
        assert creations == [], method
