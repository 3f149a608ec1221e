"""How much GPU memory a pass's targets take, read off the moderngl objects themselves: a
texture's texels x components x bytes per component, a buffer's size. What the driver adds
(alignment, mip tails, tiling) is not visible through GL and is not counted.
"""

import moderngl

RESOURCES = (moderngl.Texture, moderngl.TextureArray, moderngl.Buffer)


def resource_memory(name: str, resource) -> dict:
    """{"name", "format", "bytes"} of one texture, texture array or buffer."""
    if isinstance(resource, moderngl.Buffer):
        return {"name": name, "format": "buffer", "bytes": resource.size}
    layers = resource.layers if isinstance(resource, moderngl.TextureArray) else 1
    width, height = resource.size[:2]
    component_bytes = int(resource.dtype[1:])  # moderngl dtypes: f1, u1, f2, u4, f4, ...
    kind = "depth " if getattr(resource, "depth", False) else ""
    layered = f" x {layers} layers" if layers > 1 else ""
    return {"name": name, "format": f"{kind}{resource.components}x{resource.dtype}{layered}",
            "bytes": width * height * layers * resource.components * component_bytes}


def held_memory(owner, prefix: str = "") -> list[dict]:
    """Every texture and buffer `owner` holds as an attribute, and those its `targets` holds:
    what a pass or a reflection method keeps between frames."""
    rows = []
    for name, value in vars(owner).items():
        if isinstance(value, RESOURCES):
            rows.append(resource_memory(prefix + name, value))
        elif name == "targets" and value is not None:
            rows += held_memory(value, f"{prefix}{name}.")
    return rows
