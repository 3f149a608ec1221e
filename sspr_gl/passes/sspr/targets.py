"""The SSPR's own targets, at RT size, laid out for the encoding and the storage chosen: made
once per layout, never per frame."""

from __future__ import annotations

import math
from dataclasses import dataclass

import moderngl
import numpy as np

from ...errors import UserError
from ...gl.bindings import ImageUnit, StorageBinding
from ...gl.memory import RESOURCES
from ...params import Params
from ..compute import ListShape, tiles_size
from ..targets import reflection_texture, scaled_size

EMPTY_HASH = 0xFFFFFFFF
MARGIN_KEY = 0x80000000  # a key's top bit: the texel was won by a source's margin (glsl/sspr_hash.glsl)
# The motion of a texel that shows nothing, or whose point the last frame did not see
# (glsl/sspr_motion.glsl's, which Clear fills the motion with).
MOTION_OFF_SCREEN = 2.0
# The largest RT side each encoding can address (glsl/sspr_hash.glsl): the seed's hash keeps 12
# bits per source coordinate, the exact encoding's source record 16.
MAX_RT_SIDE = {"seed": 4096, "exact": 65536}
# The sources Project runs over (packed as glsl/sspr_hash.glsl's encode_source): every one, then
# those at an edge again (glsl/sspr_sources.glsl's parts, EVERY_SOURCE and EDGE_SOURCES).
SOURCES_LIST = ListShape(StorageBinding.SOURCES, entry_uints=1, parts=2)
EVERY_SOURCE, EDGE_SOURCES = 0, 1
# The texels Resolve runs over and the source each shows, packed alike (glsl/sspr_shown.glsl).
SHOWN_LIST = ListShape(StorageBinding.SHOWN, entry_uints=2)
# The tiles of a grid (the RT's, or a temporal history's) near what Project wrote, packed alike: the
# Shown and temporal passes run over them (glsl/sspr_tiles.glsl).
TILES_LIST = ListShape(StorageBinding.TILES, entry_uints=1)


@dataclass(frozen=True)
class Layout:
    """What the SSPR's targets are for a frame: RT size (w, h), encoding and storage of the
    projection buffer, the sample stride (sample_stride()), whether Project keeps the silhouette
    walk's reach for Pick (walk_reach()), and the size of the temporal history where one is kept
    (the RT's, or the frame's with temporal upsampling: temporal.py)."""
    size: tuple[int, int]
    encoding: str  # params.ENCODINGS
    storage: str   # params.PROJECTION_BUFFERS
    sample_stride: int = 0
    walk_reach: bool = False
    history: tuple[int, int] | None = None

    @property
    def layers(self) -> int:
        return 2 if self.encoding == "exact" else 1

    def projection_defines(self) -> dict[str, int]:
        """What a shader that reads the projection buffer (glsl/sspr_projection.glsl) is compiled for."""
        return {"ENCODING_EXACT": int(self.encoding == "exact"), "PROJECTION_SSBO": int(self.storage == "ssbo")}

    @property
    def screen_history(self) -> bool:
        """Whether a history is kept apart from the RT's grid (at the screen's size), with tiles of
        its own for the temporal pass; one at the RT's size runs over the RT's (tiles.py)."""
        return self.history is not None and self.history != self.size

    def sample_defines(self) -> dict[str, int]:
        """What a shader that reads the sources' samples (glsl/screen.glsl) is compiled for."""
        return {"SAMPLE_STRIDE": self.sample_stride}

    def defines(self) -> dict[str, int]:
        """What a shader that does both is compiled for, Project's (the size is a uniform)."""
        return {**self.projection_defines(), **self.sample_defines()}

    def sampling_uniforms(self, offset: tuple[int, int]) -> dict:
        """The samples' offset (resolve.Sampling) for a shader compiled with defines(): none
        where the RT is the frame (stride 1: nothing jitters), whose shaders do not read it."""
        return {} if self.sample_stride == 1 else {"sample_offset": offset}


def sample_stride(rt_size: tuple[int, int], frame_size: tuple[int, int]) -> int:
    """The RT scale where it divides the frame's size on both axes (1: the RT is the frame),
    else 0. Where it does, the shaders find the full-size texel under an RT texel without a
    division, and no jittered sample leaves the screen (glsl/screen.glsl)."""
    scale = frame_size[0] // rt_size[0]
    return scale if (rt_size[0] * scale, rt_size[1] * scale) == tuple(frame_size) else 0


def walk_reach(params: Params) -> bool:
    """Whether Project keeps the silhouette walk's reach per source: where a second pass over the
    sources (the exact encoding's Pick) would walk again."""
    return params.encoding == "exact" and params.silhouette_search > 0


def rt_size(size: tuple[int, int], rt_scale: int, encoding: str) -> tuple[int, int]:
    rt = scaled_size(size, rt_scale)
    if max(rt) > MAX_RT_SIDE[encoding]:
        raise UserError(f"the SSPR target would be {rt[0]}x{rt[1]}, but the {encoding} encoding "
                        f"addresses source texels only up to {MAX_RT_SIDE[encoding]} per side: use "
                        f"encoding=exact, a larger rt_scale or a smaller size")
    return rt


def decode_sources(hashes: np.ndarray) -> np.ndarray:
    """The source texel (x, y) of each seed hash, -1 where empty: numpy's twin of hash_source()
    in glsl/sspr_hash.glsl, for the dump."""
    hashes = hashes.astype(np.uint32)
    return _sources(hashes, (hashes >> 7) & 0xFFF, (hashes >> 19) & 0xFFF)


def decode_exact_sources(records: np.ndarray) -> np.ndarray:
    """The source texel (x, y) of each exact-encoding record, -1 where empty (decode_source())."""
    records = records.astype(np.uint32)
    return _sources(records, records & 0xFFFF, records >> 16)


def _listed_mask(packed: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Bool (h, w) of `size`: true at each texel (or tile) a list holds, packed as the exact
    encoding packs a source."""
    mask = np.zeros((size[1], size[0]), bool)
    x, y = decode_exact_sources(packed).T
    mask[y, x] = True
    return mask


def _sources(values: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    source = np.stack([x, y], axis=-1).astype(np.int32)
    source[values == EMPTY_HASH] = -1
    return source


class SSPRTargets:
    def __init__(self, ctx: moderngl.Context, layout: Layout):
        self.layout = layout
        width, height = layout.size
        _check_fits(ctx, layout)
        if layout.storage == "ssbo":
            self.projection = ctx.buffer(reserve=width * height * layout.layers * 4)
        else:
            self.projection = ctx.texture_array((width, height, layout.layers), 1, dtype="u4")  # r32ui
        self.reflection = reflection_texture(ctx, layout.size)
        # The sources that reflect something, listed for Project (glsl/sspr_sources.glsl): room
        # for every RT texel twice (in both parts).
        self.sources = SOURCES_LIST.make(ctx, 2 * width * height)  # a source at an edge is in both parts
        # The texels that show a source, and the source, listed for Resolve (glsl/sspr_shown.glsl).
        self.shown = SHOWN_LIST.make(ctx, width * height)
        # Which tiles Project wrote into (r8ui), and the tiles near them that Shown runs over.
        self.written_tiles = ctx.texture(tiles_size(layout.size), 1, dtype="u1")
        self.shown_tiles = TILES_LIST.make(ctx, math.prod(tiles_size(layout.size)))
        if layout.walk_reach:
            self.walk_reach = ctx.texture(layout.size, 2, dtype="f2")  # rg16f: glsl/sspr_mirror.glsl
        if layout.history is not None:
            # Half floats: a blend of weight w stalls at 0.5 / (1 - w) steps of its storage, which
            # in 8 bits would be ten levels at w = 0.95.
            self.history = reflection_texture(ctx, layout.history, "f2")  # the last frame's blend
            self.blended = reflection_texture(ctx, layout.history, "f2")  # this frame's; the two swap each frame
            # How many samples' worth each pixel of the blend holds (glsl/sspr_temporal.comp).
            self.history_samples = reflection_texture(ctx, layout.history, "f2", components=1)
            self.blended_samples = reflection_texture(ctx, layout.history, "f2", components=1)
            # Where each RT texel's shown point was in the last frame's view, in uv from this
            # frame's (Resolve's, for the temporal pass): full floats, as a motion of a whole
            # screen must still land on its pixel.
            self.motion = ctx.texture(layout.size, 2, dtype="f4")
            if layout.screen_history:
                # The tiles of a screen-size history near what Project wrote, which the temporal
                # pass runs over (one at the RT's size runs over the RT's: history_tiles).
                self.screen_tiles = TILES_LIST.make(ctx, math.prod(tiles_size(layout.history)))
        self.rejection: moderngl.Texture | None = None  # keep_rejection()

    @property
    def size(self) -> tuple[int, int]:
        return self.layout.size

    @property
    def history_tiles(self) -> moderngl.Buffer:
        """The list of the history's tiles the temporal pass runs over: a screen-size history's
        own, or for one at the RT's size the RT's (listed with the reach both passes need: tiles.py)."""
        return self.screen_tiles if self.layout.screen_history else self.shown_tiles

    def bind_projection(self):
        """Where glsl/sspr_projection.glsl looks for it."""
        if self.layout.storage == "ssbo":
            self.projection.bind_to_storage_buffer(StorageBinding.PROJECTION)
        else:
            self.projection.bind_to_image(ImageUnit.PROJECTION, read=True, write=True)

    def read_projection(self) -> np.ndarray:
        """uint32 (layers, h, w), row 0 at the bottom."""
        width, height = self.layout.size
        return np.frombuffer(self.projection.read(), np.uint32).reshape(self.layout.layers, height, width).copy()

    def read_lists(self) -> dict[str, np.ndarray]:
        """The dump's view of the lists Project and Resolve ran over: each part's header (its
        indirect dispatch's group counts and its length), the RT texels Project ran over and those
        of them at an edge (which its second dispatch placed), the source Resolve read for each
        texel it ran over (-1 for those it did not), and the tiles (rows, columns) Shown and the
        temporal pass ran over, with their headers."""
        width, height = self.layout.size
        sources = SOURCES_LIST.read(self.sources)
        listed = {name: _listed_mask(entries[:, 0], self.layout.size)
                  for name, (_, entries) in zip(("listed_source", "edge_source"), sources, strict=True)}
        [(shown_header, shown)] = SHOWN_LIST.read(self.shown)
        x, y = decode_exact_sources(shown[:, 0]).T
        shown_source = np.full((height, width, 2), -1, np.int32)
        shown_source[y, x] = decode_exact_sources(shown[:, 1])
        tiles = {"shown": (self.shown_tiles, self.layout.size)}
        if self.layout.history is not None:
            tiles["history"] = (self.history_tiles, self.layout.history)
        for name, (buffer, grid) in tiles.items():
            [(header, entries)] = TILES_LIST.read(buffer)
            listed[f"{name}_tiles"] = _listed_mask(entries[:, 0], tiles_size(grid))
            listed[f"{name}_tiles_header"] = header
        return {"sources_header": np.stack([header for header, _ in sources]), **listed,
                "shown_header": shown_header, "shown_source": shown_source}

    def keep_rejection(self, wanted: bool) -> None:
        """Make or release the r8 texture of where the history was rejected, which the viewer's
        view of it reads. It is not part of the layout: showing it keeps the history."""
        if wanted and self.rejection is None:
            self.rejection = self.reflection.ctx.texture(self.layout.history, 1)
        elif not wanted and self.rejection is not None:
            self.rejection.release()
            self.rejection = None

    def swap_history(self):
        self.history, self.blended = self.blended, self.history
        self.history_samples, self.blended_samples = self.blended_samples, self.history_samples

    def release(self):
        """Every texture and buffer held: what the memory report lists (gl/memory.py), whatever the
        layout made."""
        for value in vars(self).values():
            if isinstance(value, RESOURCES):
                value.release()


def _check_fits(ctx: moderngl.Context, layout: Layout) -> None:
    width, height = layout.size
    side = ctx.info["GL_MAX_TEXTURE_SIZE"]  # the reflection is a texture in both storages
    if max(width, height) > side:
        raise UserError(f"an SSPR target of {width}x{height} is larger than this GL's {side} "
                        f"texels per side: use a larger rt_scale or a smaller size")
    limit = ctx.info["GL_MAX_SHADER_STORAGE_BLOCK_SIZE"]
    if layout.storage == "ssbo":
        needed = width * height * layout.layers * 4
        if needed > limit:
            raise UserError(f"an SSPR target of {width}x{height} needs a storage buffer of {needed} "
                            f"bytes; this GL allows {limit}: use projection_buffer=image or a "
                            f"larger rt_scale")
    lists = max(SOURCES_LIST.bytes_for(2 * width * height), SHOWN_LIST.bytes_for(width * height))
    if lists > limit:
        raise UserError(f"an SSPR target of {width}x{height} needs lists of up to {lists} bytes in one "
                        f"storage buffer; this GL allows {limit}: use a larger rt_scale or a smaller size")
