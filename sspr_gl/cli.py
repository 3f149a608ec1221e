"""The `sspr` command.

    sspr render [SCENE] --out DIR [--size WxH] [--preset FILE] [--camera-pos x,y,z]
                [--camera-target x,y,z] [--camera-up x,y,z] [--fov DEG] [--set name=value]...
                [--dump] [--reference] [--gl-backend egl|osmesa]
    sspr view [SCENE] [--size WxH] [--preset FILE] [--set name=value]... [--frames N [--screenshot PNG]]
    sspr bench [--scenes SCENE...] [--sizes WxH...] [--quick] [--runs N] [--gl-backend egl|osmesa]
               --out DIR
    sspr hardcases --out DIR [--gl-backend egl|osmesa]
    sspr gaps [SCENE ...] --out DIR [--size WxH] [--cameras N] [--seed N] [--set name=value]...
              [--gl-backend egl|osmesa]
    sspr tune [SCENE ...] --out DIR [--size WxH] [--cameras N | --camera-file FILE]
              [--budget-ms MS | --budget-fraction F] [--trials N] [--params a,b,...] [--seed N]
              [--flicker-weight W] [--set name=value]... [--gl-backend egl|osmesa]
    sspr params

Bad input of any kind (flags, scene files, parameters, a missing GL driver) ends with one line
on stderr and exit status 2; Ctrl-C with one line and status 130 (errors.py). Outputs are
written only after the whole run, each file under a temporary name first, so a failed run leaves
nothing half-written in DIR, and a run removes what an earlier one left there that it does not
write itself.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import re
import shlex
import sys
from pathlib import Path

from . import params as params_module
from . import resources
from .errors import EXIT_BAD_INPUT, UserError, exit_status, what_is_at
from .frame import Frame, Renderer
from .gl.context import BACKEND_VARIABLE, BACKENDS, create_headless_context, renderer_info
from .output import check_writable_directory, make_directory, save_npz, unpremultiply, write_outputs, write_png
from .preset import load_preset
from .scene import load_scene, scene_name
from .scene.camera import FOV_RANGE
from .scene.limits import WORLD_LIMIT
from .timing import timer_for
from .tools import bench, gaps, hardcases, metrics, report, tune

RENDER_OUTPUTS = ("final.png", "reflection.png", "render.json", "reference.png", "ceiling.png", "error.png",
                  "buffers.npz")


class Parser(argparse.ArgumentParser):
    """argparse with its error as one line (the usage is one --help away), as every other bad
    input is."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


# A whole number as a command line writes one: ASCII digits, perhaps signed (int() also takes
# other scripts' digits, spaces and underscores). The ranges refuse the signs they do not admit.
WHOLE_NUMBER = re.compile(r"[+-]?[0-9]+")


def whole_number(text: str) -> int | None:
    if not WHOLE_NUMBER.fullmatch(text):
        return None
    try:
        return int(text)
    except ValueError:  # more digits than int() converts (sys.get_int_max_str_digits)
        return None


def size_argument(text: str) -> tuple[int, int]:
    parts = [whole_number(part) for part in text.lower().split("x")]
    if len(parts) != 2 or None in parts:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, e.g. 1280x720, got {text!r}")
    width, height = parts
    if not (1 <= width <= 16384 and 1 <= height <= 16384):
        raise argparse.ArgumentTypeError(f"width and height must be 1 .. 16384, got {text!r}")
    return width, height


def vector_argument(text: str) -> tuple[float, float, float]:
    try:
        values = tuple(params_module.read_number(part) for part in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) and abs(v) <= WORLD_LIMIT for v in values):
        raise argparse.ArgumentTypeError(f"expected three numbers x,y,z within ±{WORLD_LIMIT:g}, got {text!r}")
    return values


# More frames, runs, cameras or trials than any session runs: a count past it is a slip of the keys.
MOST_COUNT = 1_000_000


def positive_int_argument(text: str) -> int:
    value = whole_number(text) or 0
    if not 1 <= value <= MOST_COUNT:
        raise argparse.ArgumentTypeError(f"expected a whole number from 1 to {MOST_COUNT:,}, got {text!r}")
    return value


def seed_argument(text: str) -> int:
    value = whole_number(text)
    if value is None or not 0 <= value < 2**32:
        raise argparse.ArgumentTypeError(f"expected a whole number in 0 .. {2**32 - 1}, got {text!r}")
    return value


def positive_float_argument(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


# The most a tuner's budget may be: a thousand seconds a frame, or a thousand thousand scene
# passes, is no budget, and far past it the plot's log axis that marks it overflows.
MOST_BUDGET = 1e6


def budget_argument(text: str) -> float:
    value = positive_float_argument(text)
    if value > MOST_BUDGET:
        raise argparse.ArgumentTypeError(f"expected a positive number up to {MOST_BUDGET:g}, got {text!r}")
    return value


def fov_argument(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not FOV_RANGE[0] <= value <= FOV_RANGE[1]:
        raise argparse.ArgumentTypeError(f"expected degrees in {FOV_RANGE[0]:g} .. {FOV_RANGE[1]:g}, got {text!r}")
    return value


def directory_argument(text: str) -> Path:
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a directory, got an empty path")
    return Path(text)


def file_argument(text: str) -> Path:
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a file, got an empty path")
    return Path(text)


def preset_argument(text: str) -> Path:
    """A preset file, or the name of a shipped one (scenes/presets/) where no such file is."""
    path = file_argument(text)
    shipped = resources.presets_dir() / f"{text}.toml"
    try:
        return shipped if not path.exists() and shipped.is_file() else path
    except OSError as error:  # a name longer than the system allows
        raise argparse.ArgumentTypeError(f"cannot look up {text}: {error.strerror}") from None


def _add_gl_backend(command: argparse.ArgumentParser) -> None:
    command.add_argument("--gl-backend", choices=BACKENDS, metavar="|".join(BACKENDS),
                         help=f"how the OpenGL context is made (default: ${BACKEND_VARIABLE}, else "
                              f"{BACKENDS[0]}); osmesa is for machines where EGL does not work")


def _add_out(command: argparse.ArgumentParser) -> None:
    command.add_argument("--out", required=True, type=directory_argument, metavar="DIR", help="output directory")


def _add_scene(command: argparse.ArgumentParser) -> None:
    command.add_argument("scene", nargs="?", metavar="SCENE",
                         help=f"a shipped scene's name ({', '.join(resources.shipped_scene_names())}) or a path "
                              "to a .toml file; default: default")


def _add_set(command: argparse.ArgumentParser, help_text: str) -> None:
    command.add_argument("--set", action="append", default=[], metavar="name=value", dest="assignments",
                         help=help_text + ": " + ", ".join(params_module.SPECS))


def build_parser() -> Parser:
    parser = Parser(prog="sspr", description="Screen Space Planar Reflections (OpenGL 4.3 compute).",
                    allow_abbrev=False)
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name, **kwargs) -> Parser:
        return commands.add_parser(name, allow_abbrev=False, **kwargs)

    render = command("render", help="render a scene headless to PNG + JSON",
                     description="Render one frame of a scene headless (EGL or OSMesa).")
    _add_scene(render)
    _add_out(render)
    render.add_argument("--size", type=size_argument, default=(1280, 720), metavar="WxH",
                        help="image size in pixels (default 1280x720)")
    render.add_argument("--preset", type=preset_argument, metavar="FILE",
                        help="apply a preset (a TOML of camera and parameters, as the viewer saves and "
                             "`sspr tune` writes, or a shipped one's name: "
                             f"{', '.join(resources.shipped_preset_names())}) over the scene; the flags below "
                             "apply over both")
    render.add_argument("--camera-pos", type=vector_argument, metavar="x,y,z", help="override the camera position")
    render.add_argument("--camera-target", type=vector_argument, metavar="x,y,z", help="override the camera target")
    render.add_argument("--camera-up", type=vector_argument, metavar="x,y,z", help="override the camera up vector")
    render.add_argument("--fov", type=fov_argument, metavar="DEG", help="override the vertical field of view")
    _add_set(render, "set a parameter (repeatable)")
    render.add_argument("--dump", action="store_true", help="also write buffers.npz (docs/reference.md)")
    render.add_argument("--reference", action="store_true",
                        help="also render the planar reference and the ceiling: writes reference.png, "
                             "ceiling.png, error.png (FLIP heat map) and the error metrics in render.json")
    _add_gl_backend(render)
    render.set_defaults(run=run_render)

    view = command("view", help="the interactive viewer (glfw window, imgui controls)",
                   description="Open the viewer: the scene with SSPR, a control for every parameter, "
                               "display modes, timings, presets and screenshots.")
    _add_scene(view)
    view.add_argument("--size", type=size_argument, default=(1280, 720), metavar="WxH",
                      help="window size in pixels (default 1280x720)")
    view.add_argument("--preset", type=preset_argument, metavar="FILE",
                      help="start from a preset (parameters and camera, as the viewer saves them, or a "
                           f"shipped one's name: {', '.join(resources.shipped_preset_names())})")
    _add_set(view, "set a parameter (repeatable)")
    view.add_argument("--frames", type=positive_int_argument, metavar="N", help="draw N frames, then exit")
    view.add_argument("--screenshot", type=file_argument, metavar="PNG",
                      help="with --frames: write the last frame, UI included, to this PNG")
    view.set_defaults(run=run_view)

    bench_command = command("bench", help="speed against error, and how the cost scales",
                            description="Time every reflection method and measure its error against the "
                                        "planar reference, and the flicker along camera paths; writes report.md, "
                                        "results.json, speed_vs_error.png, scaling.png and "
                                        "flicker_vs_cost.png. Ctrl-C stops and writes "
                                        "what is done, marked partial.")
    bench_command.add_argument("--scenes", nargs="+", metavar="SCENE",
                               help="scenes to measure (default: every shipped scene; with --quick: default hall)")
    bench_command.add_argument("--sizes", nargs="+", type=size_argument, metavar="WxH",
                               help="image sizes (default: 640x360 1280x720; with --quick: 320x180)")
    bench_command.add_argument("--quick", action="store_true",
                               help="fewer runs, scenes, sizes and triangle counts: a couple of minutes on a CPU")
    bench_command.add_argument("--runs", type=positive_int_argument, metavar="N",
                               help="timed frames per configuration (default 15; with --quick 3)")
    _add_out(bench_command)
    _add_gl_backend(bench_command)
    bench_command.set_defaults(run=run_bench)

    hard = command("hardcases", help="the views and settings that stress SSPR, in both encodings",
                   description="Render every hard case (sspr_gl/tools/hardcases.py) in each encoding, "
                               "measure it against the planar reference and write report.md and "
                               "results.json. Ctrl-C stops and writes what is done, marked partial.")
    _add_out(hard)
    _add_gl_backend(hard)
    hard.set_defaults(run=run_hardcases)

    gap_command = command("gaps", help="the gap to the ceiling over camera poses around each scene",
                          description="Render each scene from its camera and the poses around it that `sspr "
                                      "tune` uses, with the bump, fades and stretch off, measure each against "
                                      "the planar reference and the ceiling, and write report.md and "
                                      "results.json: each pose's gap (on the edges, the interior, within and "
                                      "beyond the samples) and each scene's mean, worst and pooled gap. Ctrl-C "
                                      "stops and writes what is done, marked partial.")
    gap_command.add_argument("scenes", nargs="*", metavar="SCENE",
                             help="shipped scenes' names or .toml paths (default: every shipped scene)")
    _add_out(gap_command)
    gap_command.add_argument("--size", type=size_argument, default=(640, 360), metavar="WxH",
                             help="image size in pixels (default 640x360)")
    gap_command.add_argument("--cameras", type=positive_int_argument, default=12, metavar="N",
                             help="per scene, its camera and N - 1 views around it (default 12)")
    gap_command.add_argument("--seed", type=seed_argument, default=0, metavar="N",
                             help="seeds the views (default 0)")
    _add_set(gap_command, "a parameter over each scene's (repeatable)")
    _add_gl_backend(gap_command)
    gap_command.set_defaults(run=run_gaps)

    tuner = command("tune", help="search the SSPR parameters against the planar reference under a time budget",
                    description="Search the parameters (optuna TPE, seeded) for the lowest error of the final "
                                "floor against the planar reference over several cameras, under a per-frame "
                                "budget for the reflection; writes best.toml (a preset for sspr render "
                                "--preset and the viewer), report.md, tuning.png and trials.json. Ctrl-C "
                                "stops after the trial under way and writes the best so far, marked partial.")
    tuner.add_argument("scenes", nargs="*", metavar="SCENE",
                       help="one or more shipped scenes' names or .toml paths (default: default); over several, "
                            "one value per parameter is searched for all, from params.py's defaults")
    _add_out(tuner)
    tuner.add_argument("--size", type=size_argument, default=(1280, 720), metavar="WxH",
                       help="image size in pixels (default 1280x720)")
    cameras = tuner.add_mutually_exclusive_group()
    cameras.add_argument("--cameras", type=positive_int_argument, default=5, metavar="N",
                         help="per scene, its camera and N - 1 views around it (orbit, height and pitch, "
                              "from --seed; default 5)")
    cameras.add_argument("--camera-file", type=file_argument, metavar="FILE",
                         help="a TOML file of [[cameras]] tables (position, target; up, fov_y, near, far "
                              "default to the scene camera's); one scene only")
    budget = tuner.add_mutually_exclusive_group()
    budget.add_argument("--budget-ms", type=budget_argument, metavar="MS",
                        help="settings whose reflection takes longer per frame are infeasible")
    budget.add_argument("--budget-fraction", type=budget_argument, metavar="F",
                        help="a budget relative to the machine: F times the scene pass's time, measured "
                             "in the same run (e.g. 0.5)")
    tuner.add_argument("--trials", type=positive_int_argument, default=100, metavar="N", help="trials (default 100)")
    tuner.add_argument("--flicker-weight", type=positive_float_argument, metavar="W",
                       help="count flicker too: the error plus W times the mean flicker (docs/reference.md) on "
                            "a short dolly from each camera")
    tuner.add_argument("--params", metavar="a,b,...",
                       help="the parameters to search, comma-separated (default: " + ", ".join(tune.DEFAULT_SEARCH)
                            + ")")
    tuner.add_argument("--seed", type=seed_argument, default=0, metavar="N",
                       help="seeds the cameras and the sampler (default 0)")
    _add_set(tuner, "a starting parameter (repeatable); the truth is an ideal mirror in the floor with the "
                    "starting floor look (noise, SSPR intensity, FinalColor)")
    _add_gl_backend(tuner)
    tuner.set_defaults(run=run_tune)

    listing = command("params", help="list the parameters, their defaults and ranges",
                      description="Print the parameter table (Markdown).")
    listing.set_defaults(run=lambda args: print(params_module.markdown_table()))
    return parser


def value_options(parser: argparse.ArgumentParser) -> set[str]:
    """Every option string, of the parser and its subcommands, that takes a value."""
    options = set()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for subparser in action.choices.values():
                options |= value_options(subparser)
        elif action.option_strings and action.nargs != 0:
            options.update(action.option_strings)
    return options


def joined_negative_values(parser: argparse.ArgumentParser, argv: list[str]) -> list[str]:
    """`--camera-pos -3,1,2` as `--camera-pos=-3,1,2`: argparse takes a value that starts with
    "-" for an option unless it is a plain negative number, so a negative vector, size or seed
    written as users write it would be refused as a missing value."""
    takes_value = value_options(parser)
    joined, index = [], 0
    while index < len(argv):
        token = argv[index]
        following = argv[index + 1] if index + 1 < len(argv) else None
        if (token in takes_value and following is not None and following.startswith("-")
                and following not in takes_value and following[1:2] not in ("", "-")
                and not following[1:2].isalpha()):
            joined.append(f"{token}={following}")
            index += 2
        else:
            joined.append(token)
            index += 1
    return joined


def run_render(args) -> None:
    scene = load_scene(args.scene)
    if args.preset:
        scene = load_preset(args.preset, scene)
    camera_changes = {key: value for key, value in (
        ("position", args.camera_pos), ("target", args.camera_target),
        ("up", args.camera_up), ("fov_y", args.fov)) if value is not None}
    if camera_changes:
        scene = scene.with_camera(**camera_changes)
    params = params_module.parse_assignments(args.assignments, scene.params, Path.cwd())
    scene.plane_height(params)  # bad input fails here, before any GL work
    params.noise_texture_path()

    ctx = create_headless_context(args.gl_backend)
    try:
        renderer = Renderer(ctx, scene)
        renderer.draw(args.size, params)  # warm-up: shader compiles and first uploads
        timer = timer_for(ctx)
        frame = renderer.render(args.size, params, timer=timer, dump=args.dump or args.reference)
        record = render_record(scene, frame, ctx, timer)
        outputs = {
            "final.png": lambda path: write_png(path, frame.final),
            "reflection.png": lambda path: write_png(path, unpremultiply(frame.reflection)),
        }
        if args.reference:
            scores, heat_map, truth = metrics.against_reference(renderer, frame)
            record["metrics"] = {**scores, "definitions": metrics.DEFINITIONS}
            ceiling = truth.ceilings[scores["ceiling"]["filter"]]
            outputs["reference.png"] = lambda path: write_png(path, truth.reference.final)
            outputs["ceiling.png"] = lambda path: write_png(path, ceiling.final)
            outputs["error.png"] = lambda path: write_png(path, heat_map)
    finally:
        ctx.release()

    outputs["render.json"] = lambda path: path.write_text(json.dumps(record, indent=2) + "\n")
    if args.dump:
        outputs["buffers.npz"] = lambda path: save_npz(path, frame.buffers)
    write_outputs(args.out, outputs, owned=RENDER_OUTPUTS)
    print(f"wrote {', '.join(outputs)} to {args.out}")


def run_view(args) -> None:
    if args.screenshot is not None:
        if args.frames is None:
            raise UserError("--screenshot needs --frames")
        if args.screenshot.suffix.lower() != ".png":
            raise UserError(f"--screenshot {args.screenshot}: the screenshot is a PNG: give a path ending in .png")
        make_directory(args.screenshot.parent, f"--screenshot {args.screenshot}:")  # before the window opens
        if what_is_at(args.screenshot, f"--screenshot {args.screenshot}") == "other":
            raise UserError(f"--screenshot {args.screenshot}: something other than a file is there: remove it")
    from .viewer.state import ViewerState  # the viewer's modules load glfw and imgui: only for `view`
    from .viewer.window import run

    state = ViewerState.of(load_scene(args.scene))
    if args.preset is not None:
        state.load_preset(args.preset)
    for assignment in args.assignments:
        state.set_text(assignment, Path.cwd())
    run(state, args.size, args.frames, args.screenshot)


def run_bench(args) -> None:
    plan = bench.Plan.make(args.scenes, args.sizes, args.quick, args.runs)
    for name in plan.scenes:
        load_scene(name)  # an unknown or broken scene fails now, not an hour in
    check_writable_directory(args.out)
    ctx = create_headless_context(args.gl_backend)
    try:
        with report.Interruption() as interruption:
            data = bench.run(ctx, plan, args.command_line, interruption)
    finally:
        ctx.release()
    bench.write(args.out, data)
    print(f"wrote {', '.join(bench.OUTPUTS)} to {args.out}")


def run_hardcases(args) -> None:
    check_writable_directory(args.out)
    ctx = create_headless_context(args.gl_backend)
    try:
        with report.Interruption() as interruption:
            data = hardcases.run(ctx, args.command_line, interruption)
    finally:
        ctx.release()
    hardcases.write(args.out, data)
    print(f"wrote {', '.join(hardcases.OUTPUTS)} to {args.out}")


def measured_params(scene, assignments: list[str], verb: str):
    """The scene's parameters with the `--set` flags over them, for a tool that measures them
    against the planar reference: checked now (the follow target, the noise texture), before a
    long run starts, and never the planar method itself."""
    start = params_module.parse_assignments(assignments, scene.params, Path.cwd())
    if start.method == "planar":
        raise UserError(f"--set method=planar: the planar method is the reference itself; {verb} sspr or ssr")
    scene.plane_height(start)
    start.noise_texture_path()
    return start


def run_gaps(args) -> None:
    plan = gaps.Plan(size=args.size, cameras=args.cameras, seed=args.seed)
    for assignment in args.assignments:
        name = assignment.partition("=")[0].strip()
        if name in gaps.MEASURED_AS:
            raise UserError(f"--set {assignment}: sspr gaps measures every pose with {name} = "
                            f"{gaps.MEASURED_AS[name]:g} (docs/reference.md)")
    scenes = {}  # by file: a scene named twice (by name and by path) is measured once
    for name in args.scenes or resources.shipped_scene_names():
        scene = load_scene(name)
        start = measured_params(scene, args.assignments, "measure")
        scenes.setdefault(scene.path.resolve(), gaps.gap_scene(scene_name(scene.path), scene, start, plan))
    check_writable_directory(args.out)
    ctx = create_headless_context(args.gl_backend)
    try:
        with report.Interruption() as interruption:
            data = gaps.run(ctx, list(scenes.values()), plan, args.command_line, interruption)
    finally:
        ctx.release()
    gaps.write(args.out, data)
    print(f"wrote {', '.join(gaps.OUTPUTS)} to {args.out}")


def run_tune(args) -> None:
    scenes = [load_scene(name) for name in dict.fromkeys(args.scenes or [None])]
    if args.camera_file and len(scenes) > 1:
        raise UserError("--camera-file: a camera file is for one scene; with several, use --cameras")
    search = tune.search_specs(None if args.params is None else [n.strip() for n in args.params.split(",")])
    tuned = []
    for scene in scenes:
        start = measured_params(scene, args.assignments, "tune")
        cameras = (tune.read_camera_file(args.camera_file, scene) if args.camera_file
                   else tune.views_around(scene, args.cameras, args.seed))
        tuned.append(tune.TunedScene(scene, start, cameras))
    start, default = tune.start_and_default(scenes, args.assignments, search, Path.cwd())
    plan = tune.Plan(size=args.size, trials=args.trials, seed=args.seed, search=search,
                     budget_ms=args.budget_ms, budget_fraction=args.budget_fraction,
                     flicker_weight=args.flicker_weight or 0.0)
    check_writable_directory(args.out)
    ctx = create_headless_context(args.gl_backend)
    try:
        with report.Interruption() as interruption:
            data = tune.run(ctx, tuned, start, default, plan, args.command_line, interruption)
    finally:
        ctx.release()
    settings = data["settings"]
    print(f"best error {settings['best']['error']:.5f} at {settings['best']['cost_ms']:.3f} ms "
          f"(default {settings['default']['error']:.5f} at {settings['default']['cost_ms']:.3f} ms)")
    tune.write(args.out, data)
    print(f"wrote {', '.join(tune.OUTPUTS)} to {args.out}")


def render_record(scene, frame: Frame, ctx, timer) -> dict:
    return {
        "scene": str(scene.path),
        "size": list(frame.view.size),
        "rt_size": list(frame.reflection_size),
        "params": frame.params.to_json(),
        "plane_y": frame.view.plane_y,
        "camera": dataclasses.asdict(scene.camera),
        "matrices": {"convention": "column vectors: clip = proj @ view @ [x, y, z, 1]",
                     "view": frame.view.eye_from_world.tolist(), "proj": frame.view.clip_from_eye.tolist()},
        "renderer": renderer_info(ctx),
        "timing": {"clock": timer.clock, "after": "one warm-up frame", "passes_ms": timer.medians()},
        "triangles": scene.triangle_count,
    }


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = build_parser()
    args = parser.parse_args(joined_negative_values(parser, argv))
    args.command_line = shlex.join(["sspr", *argv])
    return exit_status("sspr", lambda: args.run(args))


if __name__ == "__main__":
    sys.exit(main())
