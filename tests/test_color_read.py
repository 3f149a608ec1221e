"""Resolve's surface read (color_read = surface): a texel reads its winning source's colour where
its mirror ray meets the source's surface, the point the ideal mirror shows there, instead of at
the source's own sample, which lies up to a texel off. Measured against the ceiling (what the
main image holds at the mirror's true point), it closes the gap; with the LR stretch, which moves
images off the mirror's mapping, the read is the sample's."""

import numpy as np
import pytest

from sspr_gl.tools import metrics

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
