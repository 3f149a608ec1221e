"""`sspr hardcases`: the views and settings that stress SSPR's numbers, each measured in both
encodings against the planar reference.

Every case is a small scene (TOML text, as a user would write it), a camera and parameter
changes. Most use the box-and-wall scene: a unit box in front of a tall wall, so that the wall's
sources compete with the box's for the box's mirror image and a wrong pick shows as error. The
tests (tests/test_hard_cases.py) assert a bound for each case; this module makes the table that
the README links, from the same cases.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import resources
from ..errors import UserError
from ..frame import Renderer
from ..gl.context import renderer_info
from ..params import ENCODINGS, Params
from ..scene import Camera
from ..scene.loader import load_scene, load_scene_text
from . import metrics, report
from .report import markdown_table, table_number

OUTPUTS = (report.REPORT, report.RECORD)


def _vector(values) -> str:
    return "[" + ", ".join(repr(float(value)) for value in values) + "]"


def box_table(name: str, size, position, color=None, rotation=None) -> str:
    """One box of a scene file, its [[objects]] table as a user writes it."""
    lines = ["[[objects]]", f'name = "{name}"', 'shape = "box"', f"size = {_vector(size)}",
             f"position = {_vector(position)}"]
    if rotation is not None:
        lines.append(f"rotation = {_vector(rotation)}")
    if color is not None:
        lines.append(f"color = {_vector(color)}")
    return "\n".join(lines) + "\n"


def sphere_table(name: str, radius: float, position, color) -> str:
    """One finely tessellated sphere of a scene file, its [[objects]] table."""
    return "\n".join(["[[objects]]", f'name = "{name}"', 'shape = "sphere"', f"radius = {float(radius)!r}",
                      "subdivisions = 5", f"position = {_vector(position)}", f"color = {_vector(color)}"]) + "\n"


BOX_AND_WALL = """
background = [0.05, 0.05, 0.07]
[camera]
position = [0.0, 1.6, 4.0]
target = [0.0, 0.3, 0.0]
near = {near}
far = {far}
[light]
direction = [-0.3, -1.0, -0.5]
[floor]
height = {y}
extent = [40.0, 40.0]
"""

# A box 1000 units tall, 10^4 units away, seen with the near plane at 0.01.
FAR_TOWER = """
[camera]
position = [0.0, 300.0, 0.0]
target = [0.0, 400.0, -10000.0]
near = 0.01
far = 100000.0
[light]
direction = [-0.3, -1.0, -0.5]
[floor]
extent = [40000.0, 40000.0]
""" + box_table("tower", (2000.0, 1000.0, 500.0), (0.0, 500.0, -10000.0), (0.85, 0.6, 0.2))

# A ground slab whose top face lies in the plane (as in a scanned or modelled scene that brings its
# own ground) under boxes floating 0.3 above it: every source that wins a texel must be a box.
GROUND_IN_THE_PLANE = """
background = [0.05, 0.05, 0.07]
[camera]
position = [0.0, 0.3, 14.0]
target = [0.0, 0.25, 0.0]
near = 0.05
far = 600.0
[light]
direction = [0.3, -1.0, -0.5]
[floor]
extent = [400.0, 400.0]
""" + box_table("ground", (400.0, 1.0, 400.0), (0.0, -0.5, 0.0), (0.1, 0.8, 0.2)) + "".join(
    box_table(f"box_{index}", (1.0, 1.0, 1.0), (-12.0 + 6.0 * (index % 5), 0.8, 4.0 - 15.3 * (index // 5)),
              (0.8, 0.3, 0.2)) for index in range(12))
GROUND_CLEARANCE = 0.3  # of the boxes above the ground's top face

# Four tall thin columns leaning 5 degrees either way before a wall: their sides are long
# silhouettes a step at a time, which the mirror, looking up at them, stretches into streaks.
SLANTED_COLUMNS = """
background = [0.05, 0.05, 0.07]
[camera]
position = [0.0, 1.2, 5.0]
target = [0.0, 0.3, 0.0]
[light]
direction = [-0.3, -1.0, -0.5]
[floor]
extent = [40.0, 40.0]
""" + "".join(box_table(f"column_{index}", (0.25, 3.0, 0.25), (-1.5 + index, 1.5, 0.0), (0.85, 0.2, 0.15),
                        rotation=(0.0, 30.0, 5.0 if index % 2 else -5.0)) for index in range(4)) \
    + box_table("wall", (8.0, 4.0, 0.2), (0.0, 2.0, -2.0), (0.7, 0.7, 0.65))

# Twelve balls in three rows, the farther rows raised, seen from the side and above: the mirror
# looks up at them, and its own silhouette of each (where the surface turns away from it) runs
# through source texels the main view saw.
BALLS = """
background = [0.05, 0.07, 0.05]
[camera]
position = [-3.0, 2.2, 7.0]
target = [0.0, 0.5, 0.0]
[light]
direction = [-0.3, -1.0, -0.5]
[floor]
extent = [40.0, 40.0]
""" + "".join(sphere_table(f"ball_{column}_{row}", 0.6, (-3.0 + 2.0 * column, 0.6 + 0.3 * row, -1.5 * row),
                           (0.3 + 0.2 * column, 0.5, 0.8 - 0.2 * row)) for column in range(4) for row in range(3))


def box_and_wall(y: float = 0.0, near: float = 0.1, far: float = 100.0, box_y: float = 0.5) -> str:
    return (BOX_AND_WALL.format(y=y, near=near, far=far)
            + box_table("box", (1.0, 1.0, 1.0), (0.0, y + box_y, 0.0), (0.9, 0.15, 0.1))
            + box_table("wall", (4.0, 3.0, 0.2), (0.0, y + 1.5, -1.5), (0.1, 0.2, 0.9)))


def rolled(degrees: float, position=(0.0, 1.6, 4.0), target=(0.0, 0.3, 0.0)) -> Camera:
    """The camera turned about its view direction."""
    forward = np.subtract(target, position)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, (0.0, 1.0, 0.0))
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    angle = math.radians(degrees)
    return Camera(position=position, target=target, up=tuple(up * math.cos(angle) + right * math.sin(angle)))


@dataclass(frozen=True)
class Case:
    name: str
    scene: str                      # TOML text of the scene, or a shipped scene's name
    camera: Camera | None = None    # None: the scene's own
    params: dict = field(default_factory=dict)
    size: tuple[int, int] = (320, 180)
    empty: bool = False             # nothing may be reflected (a camera at or under the plane)
    why: str = ""

    def params_for(self, scene_params: Params, encoding: str) -> Params:
        return scene_params.replace(encoding=encoding, **self.params)


FAR = 1.0e5
CASES = [
    Case("upright (baseline)", box_and_wall(), why="the ordinary view every other case is compared with"),
    Case("roll 30", box_and_wall(), rolled(30.0), why="source rows no longer run along the plane"),
    Case("roll 90", box_and_wall(), rolled(90.0), why="the seed's row order runs across the plane"),
    Case("roll 180", box_and_wall(), rolled(180.0), why="upside down: the seed's order is reversed"),
    Case("straight down", box_and_wall(), Camera(position=(1.5, 6.0, 1.0), target=(1.5, 0.0, 1.0), up=(0.0, 0.0, -1.0)),
         why="the mirror images lie under what casts them"),
    Case("straight up", box_and_wall(), Camera(position=(0.0, 0.5, 2.0), target=(0.0, 6.0, 2.0), up=(0.0, 0.0, -1.0)),
         why="no floor in view: every mirror image is behind the camera"),
    Case("1e-3 above the plane", box_and_wall(),
         Camera(position=(0.0, 1.0e-3, 4.0), target=(0.0, 0.3, 0.0), near=1.0e-4),
         why="mirror images squeezed into a few rows"),
    Case("on the plane", box_and_wall(), Camera(position=(0.0, 0.0, 4.0), target=(0.0, 0.3, 0.0)), empty=True,
         why="the mirror is seen edge-on: nothing to reflect"),
    Case("under the plane", box_and_wall(), Camera(position=(0.0, -1.0, 4.0), target=(0.0, 0.3, 0.0)), empty=True,
         why="the mirror is seen from behind"),
    Case("grazing, pitch 1 degree", box_and_wall(),
         Camera(position=(0.0, 0.3, 6.0), target=(0.0, 0.3 - 6.0 * math.tan(math.radians(1.0)), 0.0)),
         why="the floor fills a thin band at the horizon"),
    Case("ground mesh in the plane, grazing", GROUND_IN_THE_PLANE, size=(1920, 300), params={"rt_scale": 4},
         why="geometry lying in the plane, lifted a hair by depth error, must not reflect itself (the "
             "planar reference keeps faces in its clip plane, so its ground shows in itself: holes here are right)"),
    Case("far geometry, near 0.01", FAR_TOWER, why="10^4 units away: needs the reversed-Z float depth"),
    Case("world far from the origin", box_and_wall(y=FAR),
         Camera(position=(0.0, FAR + 1.6, 4.0), target=(0.0, FAR + 0.3, 0.0)),
         why="plane at y = 10^5: needs the camera-relative mirror math"),
    Case("objects crossing the plane", box_and_wall(box_y=0.1),
         why="the box's lower part is under the plane and must not be reflected"),
    Case("RT 1x1", box_and_wall(), size=(8, 8), params={"rt_scale": 8}, why="one texel"),
    Case("odd size, rt_scale 4", box_and_wall(), size=(333, 187), params={"rt_scale": 4}, why="ceil rounding"),
    Case("rt_scale past the window", box_and_wall(), size=(6, 5), params={"rt_scale": 8},
         why="the RT is smaller than one RT-scale block"),
    Case("RT wider than 4096", box_and_wall(), size=(8200, 24), params={"rt_scale": 1},
         why="past the seed hash's 12 bits: the seed encoding refuses it"),
    Case("fade widths 0", box_and_wall(), params={"fade_vertical": 0.0, "fade_horizontal": 0.0}, why="hard edges"),
    Case("LR stretch off", box_and_wall(), params={"lr_stretch_intensity": 0.0}, why="the stretch's low extreme"),
    Case("slanted columns before a wall", SLANTED_COLUMNS, params=dict(metrics.NOTHING_HIDDEN),
         why="long silhouettes over a reflecting surface, stretched by the mirror: the edge between samples"),
    Case("balls: the mirror's own silhouettes", BALLS, params=dict(metrics.NOTHING_HIDDEN),
         why="a curved surface turns away from the mirror inside a source texel: the texel's image is folded"),
    Case("a box's side seen edge-on", "default",
         Camera(position=(0.72, 2.37, 6.46), target=(0.0, 0.66, 0.0)), params=dict(metrics.NOTHING_HIDDEN),
         why="the shipped default scene: the red box's side is one sample wide between the background and its front, "
             "its width inside the texel unknown"),
    Case("a column's strip between a farther and a nearer one", "hall",
         Camera(position=(-3.45, 1.93, 8.31), target=(0.0, 1.48, 0.0)), size=(640, 360),
         params=dict(metrics.NOTHING_HIDDEN),
         why="the shipped hall: a far column shows one sample wide between a farther column and a nearer one, its "
             "slanting edge placed by the silhouette walk's steps, not by a sliver's width"),
    Case("LR stretch strongest", box_and_wall(), params={"lr_stretch_threshold": 0.0, "lr_stretch_intensity": 8.0},
         why="the stretch's high extreme: it smears"),
]


def run_case(renderer: Renderer, case: Case, encoding: str) -> dict:
    """One case in one encoding: the frame's metrics against the planar reference, and what a
    user must never see (NaN or infinity in an image)."""
    params = case.params_for(renderer.scene.params, encoding)
    try:
        frame = renderer.render(case.size, params, case.camera, dump=True)
    except UserError as refusal:  # the seed's hash cannot address the RT: it says so
        return {"case": case.name, "encoding": encoding, "size": list(case.size), "refused": str(refusal)}
    scores, _, truth = metrics.against_reference(renderer, frame)
    finite = bool(np.isfinite(frame.final).all() and np.isfinite(frame.reflection).all())
    return {"case": case.name, "encoding": encoding, "size": list(case.size),
            "rt_size": list(frame.reflection_size), "finite": finite,
            "reflected_texels": int((frame.reflection[..., 3] > 0).sum()),
            "reference_texels": int((truth.reference.reflection[..., 3] > 0).sum()), **scores}


def renderer_for(ctx, case: Case) -> Renderer:
    if case.scene in resources.shipped_scene_names():
        return Renderer(ctx, load_scene(case.scene))
    return Renderer(ctx, load_scene_text(case.scene, f"<hard case: {case.name}>"))


def run(ctx, command: str, interruption: report.Interruption) -> dict:
    """Every case in both encodings; after Ctrl-C, the cases done so far, marked partial."""
    data = report.run_data("SSPR hard cases", renderer_info(ctx), "none: these are measured for accuracy only",
                           command)
    data["results"] = []
    with report.progress(len(CASES), "sspr hardcases") as bar:
        for done, case in enumerate(CASES):
            if interruption.requested:
                data["partial"] = f"stopped after {done} of {len(CASES)} cases"
                break
            renderer = renderer_for(ctx, case)
            data["results"].extend(run_case(renderer, case, encoding) for encoding in ENCODINGS)
            bar.update()
    return data


def report_markdown(data: dict) -> str:
    why = {case.name: case.why for case in CASES}
    lines = report.header_lines(data, [
        "Each case is rendered in both encodings and measured against the planar reference "
        "(docs/reference.md, metrics): holes are the fraction of the *available* floor "
        "pixels (those a screen-space method can get right), RMSE and PSNR are over the available pixels "
        "of the final image, the ceiling's PSNR on the same pixels (the best a screen-space method can do "
        "from the case's colour image) and the gap (the ceiling's PSNR minus the method's) beside them, "
        "FLIP over the whole image. Cases that must reflect nothing show the number of reflected texels."])
    rows = []
    for result in data["results"]:
        if "refused" in result:
            rows.append([result["case"], result["encoding"], f"refused: {result['refused']}", "", "", "", "", "",
                         why[result["case"]]])
        else:
            rows.append([result["case"], result["encoding"], table_number(result["holes"]),
                         table_number(result["rmse_available"], 4), table_number(result["psnr_available"], 1),
                         table_number(result["ceiling"]["psnr_available"], 1), table_number(result["gap_db"], 1),
                         table_number(result["flip"], 4), result["reflected_texels"], why[result["case"]]])
    lines += markdown_table(["case", "encoding", "holes", "RMSE available", "PSNR available", "ceiling dB", "gap dB",
                             "FLIP", "reflected texels", "why it is hard"], rows)
    return "\n".join(lines)


def write(directory: Path, data: dict) -> None:
    report.write_report(directory, data, report_markdown(data), figures={}, owned=OUTPUTS)
