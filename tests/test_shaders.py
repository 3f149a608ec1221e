"""The shader loader: includes expanded once, defines after #version, errors that name files."""

import itertools
import shutil
from pathlib import Path

import moderngl
import pytest

from sspr_gl import resources
from sspr_gl.gl import shaders
from sspr_gl.params import ENCODINGS, PROJECTION_BUFFERS, Params
from sspr_gl.passes.compute import work_group_defines
from sspr_gl.passes.sspr.project import mirror_defines
from sspr_gl.passes.sspr.quads import VALUES_PER_SOURCE
from sspr_gl.passes.sspr.shown import shown_defines
from sspr_gl.passes.sspr.sources import SOURCE_BLOCK
from sspr_gl.passes.sspr.targets import Layout

DATA = Path(__file__).parent / "data"


def test_include_expands_once_and_defines_follow_version():
    source, files = shaders.shader_source("sspr_project.comp", {"GROUP_SIZE": 8})
    lines = source.splitlines()
    version = (resources.glsl_dir() / "sspr_project.comp").read_text().splitlines()[0]
    assert version.startswith("#version") and lines[0] == version and lines[1] == "#define GROUP_SIZE 8"
    assert files == ["sspr_project.comp", "sspr_hash.glsl", "sspr_projection.glsl", "sspr_mirror.glsl",
                     "screen.glsl", "sspr_sources.glsl", "indirect_list.glsl", "indirect_groups.glsl"]
    assert source.count("uint encode_hash(") == 1
    assert "#include" not in source


SSPR_VARIANTS = [Layout((1, 1), encoding, storage, stride).defines()
                 for encoding, storage, stride in itertools.product(ENCODINGS, PROJECTION_BUFFERS, (0, 1, 2))]


@pytest.mark.parametrize("sspr_variant", SSPR_VARIANTS, ids=lambda defines: ",".join(map(str, defines.values())))
def test_every_shader_file_compiles(ctx, sspr_variant):
    glsl = resources.glsl_dir()
    # What the passes compile with (the shaders that do not read them ignore them).
    variant = {**work_group_defines(), **sspr_variant, **mirror_defines(Params()),
               "SOURCE_BLOCK": SOURCE_BLOCK, "VALUES_PER_SOURCE": VALUES_PER_SOURCE, **shown_defines()}
    for path in sorted(glsl.glob("*.comp")):
        shaders.compute_shader(ctx, path.name, variant).release()
    for fragment in sorted(glsl.glob("*.frag")):
        # A fragment shader pairs with the vertex shader of its name, or is a full-screen view
        # drawn with the viewer's triangle.
        vertex = fragment.with_suffix(".vert")
        shaders.program(ctx, vertex.name if vertex.is_file() else "viewer_quad.vert", fragment.name,
                        variant).release()


def test_compile_error_names_the_source_files(ctx, monkeypatch, tmp_path):
    shutil.copy(DATA / "broken.comp", tmp_path)  # calls a function that does not exist
    shutil.copy(resources.glsl_dir() / "sspr_hash.glsl", tmp_path)
    monkeypatch.setattr(resources, "glsl_dir", lambda: tmp_path)
    shaders._read.cache_clear()
    try:
        with pytest.raises(moderngl.Error, match=r"0=broken\.comp, 1=sspr_hash\.glsl"):
            shaders.compute_shader(ctx, "broken.comp")
    finally:
        shaders._read.cache_clear()
