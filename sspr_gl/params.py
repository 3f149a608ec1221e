"""SSPR parameters: the one typed place for their names, defaults, ranges and meaning.

`Params` holds every SSPRRender and SSPR_Bump setting of the seed. Each field carries a `Spec`
in its metadata; the CLI's `--set`, the scene files' `[sspr]` and `[floor]` tables, render.json,
the README's table and the viewer's controls all read `SPECS`, so a default or a range is written
here and nowhere else.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

from . import resources, textures
from .errors import UserError, require_file, what_is_at

# Scene files keep each group where a Unity user would look for it: the SSPRRender script's
# settings in [sspr], the floor material's (SSPR_Bump) in [floor]; which method makes the
# reflection, and the settings of the peers SSPR is measured against, in [reflection].
RENDER = "sspr"
BUMP = "floor"
REFLECTION = "reflection"
GROUPS = (REFLECTION, RENDER, BUMP)

RT_SCALES = (1, 2, 4, 8)
METHODS = ("sspr", "planar", "ssr")
ENCODINGS = ("seed", "exact")
PROJECTION_BUFFERS = ("image", "ssbo")
SWITCH = ("off", "on")
COLOR_READS = ("surface", "sample")


@dataclass(frozen=True)
class Spec:
    name: str
    group: str
    kind: str  # "float", "int", "choice", "color", "object" (a scene object's name or none), "texture"
    default: object
    doc: str
    low: float | None = None
    high: float | None = None
    choices: tuple = ()
    # Where the valid range is mostly not worth searching: the part of it `sspr tune` searches.
    tune_range: tuple[float, float] | None = None

    def range_text(self) -> str:
        if self.kind == "choice":
            return " / ".join(str(c) for c in self.choices)
        if self.kind in ("float", "int"):
            return f"{self.low:g} .. {self.high:g}"
        if self.kind == "color":
            return f"3 × {self.low:g} .. {self.high:g}"
        if self.kind == "object":
            return "an object's name, or none"
        return "a shipped name or an image path"


def _param(group, kind, default, doc, low=None, high=None, choices=(), tune_range=None):
    # The Spec is completed with its name by the loop after the class.
    return field(default=default, metadata={"spec": (group, kind, default, doc, low, high, choices, tune_range)})


@dataclass(frozen=True)
class Params:
    method: str = _param(
        REFLECTION, "choice", "sspr",
        "What makes the reflection: sspr (this project), planar (the scene re-rendered from the "
        "mirrored camera: the ground truth), ssr (screen-space ray marching).", choices=METHODS)
    ssr_max_steps: int = _param(
        REFLECTION, "int", 96,
        "SSR: most steps a reflected ray takes through the depth buffer.", 8, 1024)
    ssr_stride: float = _param(
        REFLECTION, "float", 2.0,
        "SSR: full-size pixels per step (the ray is then refined between its last two steps).", 1.0, 32.0)
    ssr_thickness: float = _param(
        REFLECTION, "float", 0.25,
        "SSR: how far behind the depth buffer's surface a ray may pass and still hit it (world units).",
        0.001, 10.0)
    ssr_max_distance: float = _param(
        REFLECTION, "float", 30.0,
        "SSR: longest reflected ray, in world units.", 0.1, 1000.0)
    follow_target: str | None = _param(
        RENDER, "object", None,
        "Scene object whose lowest point sets the reflection plane (FollowTarget); none = the floor.")
    follow_offset: float = _param(
        RENDER, "float", 0.0,
        "Added to the plane height (FollowOffset). Raise it a little when the plane sits under the "
        "surface it should reflect in.", -10.0, 10.0,
        # Half a unit (the shipped objects are about one tall) moves every reflection off the object
        # it belongs to; beyond it the error is flat, and the whole range would leave a tuner there.
        tune_range=(-0.5, 0.5))
    lr_stretch_threshold: float = _param(
        RENDER, "float", 0.7,
        "Screen LR Stretch Threshold: distance from the screen centre (0 = centre, 1 = left/right "
        "edge) beyond which reflections are stretched outwards to fill the side holes.", 0.0, 1.0)
    lr_stretch_intensity: float = _param(
        RENDER, "float", 0.0,
        "Screen LR Stretch Intensity: how strongly they are stretched (0 = off). Scales with the "
        "source's height above the plane and how far the camera looks down.", 0.0, 8.0)
    fade_vertical: float = _param(
        RENDER, "float", 0.0,
        "FadeOutScreenBorderWidthVertical: fraction of the screen height under the top edge over "
        "which reflected sources fade out (0 = hard cut).", 0.0, 1.0)
    fade_horizontal: float = _param(
        RENDER, "float", 0.0,
        "FadeOutScreenBorderWidthHorizontal: fraction of the half screen width at each side edge "
        "over which reflected sources fade out (0 = hard cut).", 0.0, 1.0)
    final_color: tuple[float, float, float] = _param(
        RENDER, "color", (1.0, 1.0, 1.0),
        "FinalColor: RGB tint multiplied into the reflection.", 0.0, 1.0)
    rt_scale: int = _param(
        RENDER, "choice", 1,
        "RTScale: the reflection is computed at ceil(W/scale) x ceil(H/scale) (SSPR, and SSR "
        "too). Higher is faster and blurrier, and flickers more in motion.", choices=RT_SCALES)
    color_read: str = _param(
        RENDER, "choice", "surface",
        "SSPR Resolve: where a texel reads its winning source's colour. surface: where the texel's "
        "mirror ray meets the plane of the source's surface (through its sample and its "
        "neighbours' on that surface), which is the point the texel shows, read bilinearly where the "
        "four texels around it are that surface; sample: at the source's own sample (the seed's "
        "read: at RT scale 1 up to a texel off). The LR stretch moves images off the mirror's "
        "mapping, so with it on the read is the sample's.", choices=COLOR_READS)
    silhouette_search: int = _param(
        RENDER, "int", 32,
        "SSPR: how many texels Project follows an edge where a surface hides another that reflects "
        "too (or the background, where the edge may only reach farther than half way), to place "
        "the edge between the samples from the steps of its staircase (as morphological "
        "antialiasing does). A mirror that magnifies the surface shows a quarter texel of "
        "misplaced edge as a streak. 0 puts every such edge half way; more costs more at "
        "occluding edges only.", 0, 64)
    temporal_history: float = _param(
        RENDER, "float", 0.0,
        "SSPR temporal history: the weight of the last frame's reflection, reprojected into this "
        "frame and clamped to what this frame shows around each texel (0 = off). Steadies the "
        "reflection in motion, most at high RT scales; reset by a cut, a resize and any change "
        "of the reflection's parameters.", 0.0, 0.95)
    temporal_jitter: str = _param(
        RENDER, "choice", "off",
        "With a temporal history at RT scale 2 and up: each frame samples the sources at another "
        "full-size texel of their RT texel's block, so the history averages the whole block.",
        choices=SWITCH)
    temporal_upsampling: str = _param(
        RENDER, "choice", "off",
        "With a temporal history at RT scale 2 and up: keep it at the screen's size instead of the "
        "RT's, each pixel taking a frame in proportion to how near an RT sample lies to it, so "
        "that the history gathers detail between the samples as they move over the content "
        "(temporal upsampling). Less flicker and error than a history at the RT's size, for a "
        "pass over every pixel near a reflection.", choices=SWITCH)
    encoding: str = _param(
        RENDER, "choice", "seed",
        "How Project picks the source nearest the plane where several land on one texel: seed (the "
        "seed's hash, source y, x and fade in one atomic: the lowest screen row wins, right for an "
        "upright camera, RT up to 4096) or exact (an atomic min of the height above the plane, "
        "then a second pass records the source that has it: right for any camera roll and RT "
        "size, one pass more).", choices=ENCODINGS)
    projection_buffer: str = _param(
        RENDER, "choice", "image",
        "What holds the projection buffer: image (an r32ui image, imageAtomicMin) or ssbo (a "
        "storage buffer, atomicMin: what Metal's RWBuffer path does). Same result, bit for bit.",
        choices=PROJECTION_BUFFERS)
    noise_texture: str = _param(
        BUMP, "texture", "ripples",
        "SSPR_Bump distortion noise: the name of a texture in scenes/textures/ or an image path "
        "(relative to the scene file, or to the working directory for --set). Its R and G "
        "channels offset the reflection lookup.")
    noise_intensity: float = _param(
        BUMP, "float", 0.006,
        "SSPR_Bump noise intensity: largest offset of the reflection lookup, in screen UV units.",
        0.0, 0.1)
    sspr_intensity: float = _param(
        BUMP, "float", 0.75,
        "SSPR_Bump SSPR intensity: how much of the reflection the floor shows where the reflection "
        "is fully present.", 0.0, 1.0)

    def __post_init__(self):
        for spec in SPECS.values():
            object.__setattr__(self, spec.name, coerce(spec, getattr(self, spec.name), spec.name))

    def replace(self, **changes) -> Params:
        return dataclasses.replace(self, **changes)

    def to_json(self) -> dict:
        return {name: getattr(self, name) for name in SPECS}

    @property
    def lr_stretches(self) -> bool:
        """Whether the LR stretch moves any reflection (its intensity above 0)."""
        return self.lr_stretch_intensity > 0.0

    def noise_texture_path(self, where: str = "noise_texture") -> Path:
        """The image file `noise_texture` names, its header checked (textures.py); `where` names
        what set it, for the message."""
        return texture_path(self.noise_texture, where)


SPECS: dict[str, Spec] = {}
for _field in dataclasses.fields(Params):
    SPECS[_field.name] = Spec(_field.name, *_field.metadata["spec"])


def is_finite(value: int | float) -> bool:
    """math.isfinite for any TOML number: an integer too large for a float is not finite either
    (math.isfinite raises for it)."""
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def coerce(spec: Spec, value, where: str):
    """Check `value` (as a TOML or Python value) against `spec`; return it in canonical form."""

    def fail(expected: str):
        raise UserError(f"{where}: expected {expected}, got {value!r}")

    def number(v):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            fail(f"a number in {spec.range_text()}")
        if not is_finite(v) or not spec.low <= v <= spec.high:
            fail(f"a number in {spec.range_text()}")
        return float(v)

    if spec.kind == "float":
        return number(value)
    if spec.kind == "color":
        if not isinstance(value, (list, tuple)) or len(value) != 3:
            fail(f"a color: three numbers in {spec.low:g} .. {spec.high:g}")
        return tuple(number(v) for v in value)
    if spec.kind == "int":
        if isinstance(value, bool) or not isinstance(value, int) or not spec.low <= value <= spec.high:
            fail(f"an integer in {spec.range_text()}")
        return value
    if spec.kind == "choice":
        # 2.0 == 2 and True == 1 in Python: only values of the choices' own type may match.
        if type(value) is not type(spec.choices[0]) or value not in spec.choices:
            fail(f"one of {spec.range_text()}")
        return value
    if spec.kind == "object":
        if value is None or value in ("", "none"):
            return None
        if not isinstance(value, str):
            fail("an object name or none")
        return value
    if not isinstance(value, str) or not value:
        fail(spec.range_text())
    return value


def read_number(text: str, kind: type = float):
    """A number as a command line writes one: ASCII, with no underscores between its digits
    (float() and int() also take other scripts' digits and Python's digit groups), else
    ValueError."""
    if not text.isascii() or "_" in text:
        raise ValueError(text)
    return kind(text)


def parse_text(spec: Spec, text: str, where: str):
    """Parse a `--set` value, written as on the command line, then check it."""
    try:
        if spec.kind == "float":
            value = read_number(text)
        elif spec.kind == "int" or spec.kind == "choice" and isinstance(spec.choices[0], int):
            value = read_number(text, int)
        elif spec.kind == "color":
            value = [read_number(part) for part in text.split(",")]
        else:
            value = text
    except ValueError:
        raise UserError(f"{where}: cannot read {text!r} as {spec.range_text()}") from None
    return coerce(spec, value, where)


def parse_assignments(assignments: list[str], base: Params, cwd: Path) -> Params:
    """Apply `--set name=value` flags on top of `base`. Relative texture paths are anchored at `cwd`."""
    changes = {}
    for item in assignments:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep:
            raise UserError(f"--set {item!r}: expected name=value")
        spec = SPECS.get(name)
        if spec is None:
            raise UserError(f"--set {item!r}: unknown parameter {name!r} (known: {', '.join(SPECS)})")
        value = parse_text(spec, text.strip(), f"--set {name}")
        if spec.kind == "texture":
            value = anchor_texture(value, cwd)
            texture_path(value, f"--set {name}")
        changes[name] = value
    return base.replace(**changes)


def texture_path(value: str, where: str) -> Path:
    """The image file a texture parameter names (a shipped name or a path), checked to be one
    that can be read."""
    if _is_shipped_name(value):
        path = resources.textures_dir() / f"{value}.png"
        if what_is_at(path, where) != "file":
            shipped = ", ".join(resources.shipped_texture_names())
            raise UserError(f"{where}: no shipped texture named {value!r} (shipped: {shipped})")
    else:
        path = Path(value)
        require_file(path, where, f"file not found: {path}")
    textures.check_image(path, where)
    return path


def parse_params(assignments=(), base: Params | None = None) -> Params:
    """Parameters from `name=value` strings, written as `--set` takes them ("rt_scale=1",
    "final_color=1,0.9,0.8"), over `base` (the defaults unless given): the Python API's way to
    make them. Relative texture paths are anchored at the working directory."""
    return parse_assignments(list(assignments), base or Params(), Path.cwd())


def _is_shipped_name(value: str) -> bool:
    return "/" not in value and "\\" not in value and not Path(value).suffix


def anchor_texture(value: str, base_dir: Path) -> str:
    """Turn a relative texture path into an absolute one; shipped names stay names."""
    return value if _is_shipped_name(value) else str((base_dir / value).resolve())


def markdown_table() -> str:
    """The parameter table of the README (and of `sspr params`)."""
    rows = ["| name | scene table | default | range | meaning |", "|---|---|---|---|---|"]
    for spec in SPECS.values():
        default = "none" if spec.default is None else (
            ",".join(f"{v:g}" for v in spec.default) if spec.kind == "color" else f"{spec.default}")
        tuned = f" (sspr tune: {spec.tune_range[0]:g} .. {spec.tune_range[1]:g})" if spec.tune_range else ""
        rows.append(f"| `{spec.name}` | `[{spec.group}]` | `{default}` | {spec.range_text()}{tuned} | {spec.doc} |")
    return "\n".join(rows)

