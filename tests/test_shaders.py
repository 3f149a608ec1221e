"""The shader loader: includes expanded once, defines after #version, errors that name files."""

import moderngl
import pytest

from sspr_gl import resources
from sspr_gl.gl import shaders


def test_include_expands_once_and_defines_follow_version():
    source, files = shaders.shader_source("sspr_project.comp", {"GROUP_SIZE": 8})
    lines = source.splitlines()
    assert lines[0] == "#version 430" and lines[1] == "#define GROUP_SIZE 8"
    assert files == ["sspr_project.comp", "sspr_hash.glsl", "screen.glsl"]
    assert source.count("uint encode_hash(") == 1
    assert "#include" not in source


def test_every_shader_file_compiles(ctx):
    glsl = resources.glsl_dir()
    for path in sorted(glsl.glob("*.comp")):
        shaders.compute_shader(ctx, path.name, {"GROUP_SIZE": 8}).release()
    for vertex in sorted(glsl.glob("*.vert")):
        shaders.program(ctx, vertex.name, vertex.with_suffix(".frag").name).release()


def test_compile_error_names_the_source_files(ctx, monkeypatch):
    broken = "#version 430\n#include \"sspr_hash.glsl\"\nlayout(local_size_x = 1) in;\nvoid main() { nope(); }\n"
    monkeypatch.setattr(shaders, "_read", lambda name: broken if name == "broken.comp" else
                        (resources.glsl_dir() / name).read_text())
    with pytest.raises(moderngl.Error, match=r"0=broken\.comp, 1=sspr_hash\.glsl"):
        shaders.compute_shader(ctx, "broken.comp")
