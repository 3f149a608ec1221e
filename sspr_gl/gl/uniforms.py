"""The one way uniforms are set: strictly.

A name the program does not have is a mistake (a typo, or a uniform the shader no longer reads),
so it raises instead of being ignored. Where a shader variant's compiler drops a uniform that
other variants read, the caller names it in `optional`.
"""

import moderngl


def set_uniforms(program: moderngl.Program | moderngl.ComputeShader, values: dict,
                 optional: frozenset[str] = frozenset()) -> None:
    """Set every uniform in `values` (bytes are written as they are: matrices from
    gl.context.upload_matrix); KeyError for a name the program lacks that is not optional."""
    for name, value in values.items():
        member = program.get(name, None)
        if member is None:
            if name in optional:
                continue
            raise KeyError(f"the shader has no active uniform {name!r} (its uniforms: "
                           f"{', '.join(sorted(uniform_names(program)))})")
        if isinstance(value, bytes):
            member.write(value)
        else:
            member.value = value


def uniform_names(program: moderngl.Program | moderngl.ComputeShader) -> set[str]:
    return {name for name in program if isinstance(program[name], moderngl.Uniform)}
