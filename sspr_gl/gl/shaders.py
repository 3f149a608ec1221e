"""Loading GLSL from glsl/ by name, with a tiny `#include "file.glsl"` step.

Every shader is compiled with the caller's defines and the binding points of gl/bindings.py.

Each file is included once per program (a second include of it is dropped), and `#line`
directives keep compiler messages pointing at the right file and line: the error message lists
which source-string number is which file.
"""

import re
from functools import cache

import moderngl

from .. import resources
from . import bindings

INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$')


@cache
def _read(name: str) -> str:
    path = resources.glsl_dir() / name
    if not path.is_file():
        raise FileNotFoundError(f"no shader {name!r} in {resources.glsl_dir()}")
    return path.read_text()


def shader_source(name: str, defines: dict[str, object] | None = None) -> tuple[str, list[str]]:
    """The source of `name` with its includes expanded and `defines` put after #version.
    Returns the source and the file name of each source-string number used in #line."""
    files: list[str] = []
    out: list[str] = []

    def expand(file: str):
        index = len(files)
        files.append(file)
        for number, line in enumerate(_read(file).splitlines(), start=1):
            match = INCLUDE.match(line)
            if match:
                if match.group(1) not in files:
                    expand(match.group(1))
                out.append(f"#line {number + 1} {index}")
            elif line.startswith("#version"):
                out.append(line)
                out.extend(f"#define {key} {value}" for key, value in (defines or {}).items())
                out.append(f"#line {number + 1} {index}")
            else:
                out.append(line)

    expand(name)
    return "\n".join(out) + "\n", files


def _compile(build, names: list[str], defines):
    defines = {**(defines or {}), **bindings.glsl_defines()}
    sources, files = [], []
    for name in names:
        source, used = shader_source(name, defines)
        sources.append(source)
        files.append(used)
    try:
        return build(*sources)
    except moderngl.Error as error:
        legend = "; ".join(f"{name}: " + ", ".join(f"{i}={f}" for i, f in enumerate(used))
                           for name, used in zip(names, files, strict=True))
        raise moderngl.Error(f"{error}\n(source-string numbers: {legend})") from None


def compute_shader(ctx: moderngl.Context, name: str, defines=None) -> moderngl.ComputeShader:
    return _compile(ctx.compute_shader, [name], defines)


def program(ctx: moderngl.Context, vertex: str, fragment: str, defines=None) -> moderngl.Program:
    return _compile(lambda vs, fs: ctx.program(vertex_shader=vs, fragment_shader=fs),
                    [vertex, fragment], defines)
