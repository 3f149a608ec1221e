"""The parameter object: every default valid, ranges enforced, NaN and wrong types refused."""

import math
from pathlib import Path

import pytest
from PIL import Image

from sspr_gl.errors import UserError
from sspr_gl.params import SPECS, Params, coerce, markdown_table, parse_assignments
from sspr_gl.passes import REFLECTION_METHODS


def test_defaults_are_valid_and_documented():
    params = Params()
    for spec in SPECS.values():
        assert getattr(params, spec.name) == spec.default
        assert spec.doc and spec.range_text()
    assert set(SPECS) == {"method", "ssr_max_steps", "ssr_stride", "ssr_thickness", "ssr_max_distance",
                          "follow_target", "follow_offset", "lr_stretch_threshold", "lr_stretch_intensity",
                          "fade_vertical", "fade_horizontal", "final_color", "rt_scale", "temporal_history",
                          "temporal_jitter", "temporal_upsampling", "encoding", "color_read", "silhouette_search",
                          "projection_buffer", "noise_texture",
                          "noise_intensity", "sspr_intensity"}


@pytest.mark.parametrize("name", [s.name for s in SPECS.values() if s.kind in ("float", "int")])
def test_numbers_take_their_bounds_and_refuse_beyond(name):
    spec = SPECS[name]
    assert coerce(spec, spec.low, name) == spec.low
    assert coerce(spec, spec.high, name) == spec.high
    step = 1 if spec.kind == "int" else 1e-6
    for bad in (spec.low - step, spec.high + step, math.nan, math.inf, True, "1", None):
        with pytest.raises(UserError, match=name):
            coerce(spec, bad, name)


def test_rt_scale_is_one_of_the_choices():
    spec = SPECS["rt_scale"]
    assert [coerce(spec, v, "rt_scale") for v in (1, 2, 4, 8)] == [1, 2, 4, 8]
    for bad in (0, 3, 16, 2.5, True, "2"):
        with pytest.raises(UserError, match="one of 1 / 2 / 4 / 8"):
            coerce(spec, bad, "rt_scale")


def test_method_is_one_of_the_reflection_methods():
    spec = SPECS["method"]
    assert set(spec.choices) == set(REFLECTION_METHODS)
    assert coerce(spec, "planar", "method") == "planar"
    with pytest.raises(UserError, match="sspr / planar / ssr"):
        coerce(spec, "cubemap", "method")


def test_colour_needs_three_numbers_in_range():
    spec = SPECS["final_color"]
    assert coerce(spec, [1, 0.5, 0], "c") == (1.0, 0.5, 0.0)
    for bad in ([1, 1], [1, 1, 1, 1], [1, 2, 1], [math.nan, 0, 0], "white"):
        with pytest.raises(UserError):
            coerce(spec, bad, "c")


def test_follow_target_none_spellings():
    spec = SPECS["follow_target"]
    assert coerce(spec, "", "f") is None and coerce(spec, "none", "f") is None
    assert coerce(spec, "statue", "f") == "statue"


def test_set_flags_parse_as_the_command_line_writes_them(tmp_path):
    (tmp_path / "my").mkdir()
    Image.new("RGB", (4, 4)).save(tmp_path / "my" / "noise.png")
    params = parse_assignments(["rt_scale=4", "final_color=0.5, 1, 1", "follow_target=none",
                                "noise_texture=my/noise.png", "fade_vertical=0"], Params(), tmp_path)
    assert params.rt_scale == 4 and params.final_color == (0.5, 1.0, 1.0) and params.follow_target is None
    assert params.noise_texture == str(tmp_path / "my" / "noise.png")
    assert params.fade_vertical == 0.0


def test_constructing_params_validates():
    with pytest.raises(UserError, match="sspr_intensity"):
        Params(sspr_intensity=1.5)
    with pytest.raises(UserError, match="noise_intensity"):
        Params().replace(noise_intensity=-0.1)


def test_reference_parameter_table_is_the_generated_one():
    reference = (Path(__file__).parent.parent / "docs" / "reference.md").read_text()
    assert markdown_table() in reference, \
        "docs/reference.md's parameter table is stale: paste the output of `sspr params`"
