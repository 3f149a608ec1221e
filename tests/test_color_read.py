"""Resolve's surface read (color_read = surface): a texel reads its winning source's colour where
its mirror ray meets the source's surface, the point the ideal mirror shows there, instead of at
the source's own sample, which lies up to a texel off. Measured against the ceiling (what the
main image holds at the mirror's true point), it closes the gap; at a crease it reads the face the
mirror sees; with the LR stretch, which moves images off the mirror's mapping, the read is the
sample's."""

import numpy as np
import pytest

from sspr_gl.frame import Renderer
from sspr_gl.scene import Camera
from sspr_gl.scene.loader import load_scene_text
from sspr_gl.tools import hardcases, metrics

SIZE = (320, 180)
SCENES = ("default", "dense", "hall")


@pytest.fixture(scope="module")
def gaps(renderers):
    """The gap to the ceiling at RT scale 1, nothing hidden, in each read, for each scene."""
    table = {}
    for name in SCENES:
        renderer = renderers(name)
        params = renderer.scene.params.replace(rt_scale=1, **metrics.NOTHING_HIDDEN)
        truth = metrics.Truth.of(renderer, SIZE, params)
        for read in ("sample", "surface"):
            frame = renderer.render(SIZE, params.replace(color_read=read), dump=True)
            table[name, read] = metrics.evaluate(frame, truth)[0]
    return table


@pytest.mark.parametrize("name", SCENES)
def test_the_surface_read_is_never_further_from_the_ceiling(gaps, name):
    assert gaps[name, "surface"]["gap_db"] <= gaps[name, "sample"]["gap_db"] + 0.1
    assert gaps[name, "surface"]["classes"]["edges"]["rmse"] <= gaps[name, "sample"]["classes"]["edges"]["rmse"]


def test_the_surface_read_closes_the_gap(gaps):
    gained = [gaps[name, "sample"]["gap_db"] - gaps[name, "surface"]["gap_db"] for name in SCENES]
    assert np.mean(gained) >= 1.0, gained


def test_with_the_lr_stretch_the_read_is_the_samples(renderers):
    renderer = renderers("default")
    params = renderer.scene.params.replace(rt_scale=1, lr_stretch_intensity=1.0)
    sample = renderer.render(SIZE, params.replace(color_read="sample")).final
    surface = renderer.render(SIZE, params.replace(color_read="surface")).final
    assert np.array_equal(sample, surface)


def test_a_face_is_read_up_to_its_crease_not_past_it(ctx):
    """The main view sees the box's top beside its front; the mirror sees only the front (the top
    from behind). A texel a front-face source wins shows the front, flat-shaded: one colour. Where
    the read took its plane through a neighbour on the top, or mixed the top in bilinearly, 1.4 %
    of them moved more than 5 % of the way to the top's colour on llvmpipe; now 0.1 %."""
    renderer = Renderer(ctx, load_scene_text(hardcases.box_and_wall(), "<box and wall>"))
    params = renderer.scene.params.replace(rt_scale=1, **metrics.NOTHING_HIDDEN)
    moved, front_texels = 0, 0
    for position in ((0.0, 1.6, 4.0), (1.0, 2.5, 3.0)):
        frame = renderer.render(SIZE, params, Camera(position=position, target=(0.0, 0.3, 0.0)), dump=True)
        buffers = frame.buffers
        world = metrics.world_from_depth(buffers["depth"], frame.view.clip_from_world)
        on_box = (buffers["depth"] > 0) & (np.abs(world[..., 0]) < 0.5)
        front = on_box & (np.abs(world[..., 2] - 0.5) < 1e-3) & (world[..., 1] > 0.02)
        top = on_box & (np.abs(world[..., 1] - 1.0) < 1e-3) & (np.abs(world[..., 2]) < 0.5)
        front_color = np.median(buffers["color"][front][:, :3], axis=0)
        top_color = np.median(buffers["color"][top][:, :3], axis=0)
        sources = buffers["source"]
        won = sources[..., 0] >= 0
        won_by_front = np.zeros_like(won)
        won_by_front[won] = front[sources[won][:, 1], sources[won][:, 0]]
        toward_top = (top_color - front_color) / np.linalg.norm(top_color - front_color) ** 2
        share_of_top = (buffers["reflection"][..., :3][won_by_front] - front_color) @ toward_top
        moved += int((share_of_top > 0.05).sum())
        front_texels += int(won_by_front.sum())
    assert front_texels > 2000
    assert moved <= 0.002 * front_texels, (moved, front_texels)


def test_a_texel_a_hidden_face_wins_reads_the_face_the_mirror_sees(renderers):
    """A view of the shipped default scene (the twelfth of tune.sample_cameras' seed 0, written out
    in full: a few texels hold the gap, so its last digits matter) sees the boxes' tops beside
    their fronts. A source in a top's last row before the crease (the mirror sees the top from
    behind) wins texels of the front's image: read on its own plane they showed the top's shade,
    4.3 dB under the ceiling on llvmpipe; reading the neighbour across the crease, on the front, 2.5."""
    renderer = renderers("default")
    camera = Camera(position=(1.2744068361330039, 1.822274278366566, 6.373843990561541),
                    target=(0.0, 0.09354325991426438, 0.0))
    params = renderer.scene.params.replace(rt_scale=1, **metrics.NOTHING_HIDDEN)
    truth = metrics.Truth.of(renderer, (640, 360), params, camera)
    gap = metrics.evaluate(renderer.render((640, 360), params, camera, dump=True), truth)[0]["gap_db"]
    assert gap <= 3.5
