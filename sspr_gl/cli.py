"""The `sspr` command.

    sspr render [SCENE] --out DIR [--size WxH] [--preset FILE] [--camera-pos x,y,z]
                [--camera-target x,y,z] [--camera-up x,y,z] [--fov DEG] [--set name=value]...
                [--dump] [--reference] [--gl-backend egl|osmesa]
    sspr bench [--scenes SCENE...] [--sizes WxH...] [--quick] [--runs N] [--gl-backend egl|osmesa]
               --out DIR
    sspr hardcases --out DIR [--gl-backend egl|osmesa]
    sspr tune [SCENE] --out DIR [--size WxH] [--cameras N | --camera-file FILE]
              [--budget-ms MS | --budget-fraction F] [--trials N] [--params a,b,...] [--seed N]
              [--set name=value]... [--gl-backend egl|osmesa]
    sspr params

Bad input of any kind (flags, scene files, parameters, a missing GL driver) ends with one line
on stderr and exit status 2. Outputs are written only after the whole frame has rendered, each
file under a temporary name first, so a failed run leaves nothing half-written in DIR.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import shlex
import sys
from pathlib import Path

from . import bench, hardcases, metrics, tune
from . import params as params_module
from .errors import UserError, exit_status
from .frame import Frame, Renderer
from .gl.context import BACKEND_VARIABLE, BACKENDS, create_headless_context, renderer_info
from .output import save_npz, unpremultiply, write_outputs, write_png
from .preset import load_preset
from .scene import load_scene
from .timing import timer_for



def size_argument(text: str) -> tuple[int, int]:
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, e.g. 1280x720, got {text!r}") from None
    if not (1 <= width <= 16384 and 1 <= height <= 16384):
        raise argparse.ArgumentTypeError(f"width and height must be 1 .. 16384, got {text!r}")
    return width, height


def _vec3(text: str) -> tuple[float, float, float]:
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected three finite numbers x,y,z, got {text!r}")
    return values


def positive_int_argument(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 1, got {text!r}")
    return value


def _fov(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not 0.0 < value < 180.0:
        raise argparse.ArgumentTypeError(f"expected degrees between 0 and 180, got {text!r}")
    return value


def _add_gl_backend(command: argparse.ArgumentParser) -> None:
    command.add_argument("--gl-backend", choices=BACKENDS, metavar="|".join(BACKENDS),
                         help=f"how the OpenGL context is made (default: ${BACKEND_VARIABLE}, else "
                              f"{BACKENDS[0]}); osmesa is for machines where EGL does not work")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sspr", description="Screen Space Planar Reflections (OpenGL 4.3 compute).")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    render = commands.add_parser("render", help="render a scene headless to PNG + JSON",
                                 description="Render one frame of a scene headless (EGL or OSMesa).")
    render.add_argument("scene", nargs="?", metavar="SCENE",
                        help="a shipped scene's name (default, hall, dense) or a path to a .toml file; "
                             "default: default")
    render.add_argument("--out", required=True, type=Path, metavar="DIR", help="output directory")
    render.add_argument("--size", type=size_argument, default=(1280, 720), metavar="WxH",
                        help="image size in pixels (default 1280x720)")
    render.add_argument("--preset", type=Path, metavar="FILE",
                        help="apply a preset (a TOML of camera and parameters, as the viewer saves and "
                             "`sspr tune` writes) over the scene; the flags below apply over both")
    render.add_argument("--camera-pos", type=_vec3, metavar="x,y,z", help="override the camera position")
    render.add_argument("--camera-target", type=_vec3, metavar="x,y,z", help="override the camera target")
    render.add_argument("--camera-up", type=_vec3, metavar="x,y,z", help="override the camera up vector")
    render.add_argument("--fov", type=_fov, metavar="DEG", help="override the vertical field of view")
    render.add_argument("--set", action="append", default=[], metavar="name=value", dest="assignments",
                        help="set a parameter (repeatable): " + ", ".join(params_module.SPECS))
    render.add_argument("--dump", action="store_true", help="also write buffers.npz (see README)")
    render.add_argument("--reference", action="store_true",
                        help="also render the planar reference: writes reference.png, error.png (FLIP "
                             "heat map) and the error metrics in render.json")
    _add_gl_backend(render)
    render.set_defaults(run=run_render)

    bench = commands.add_parser("bench", help="speed against error, and how the cost scales",
                                description="Time every reflection method and measure its error "
                                            "against the planar reference; writes report.md, "
                                            "results.json, speed_vs_error.png and scaling.png.")
    bench.add_argument("--scenes", nargs="+", metavar="SCENE",
                       help="scenes to measure (default: default hall dense; with --quick: default hall)")
    bench.add_argument("--sizes", nargs="+", type=size_argument, metavar="WxH",
                       help="image sizes (default: 640x360 1280x720; with --quick: 320x180)")
    bench.add_argument("--quick", action="store_true",
                       help="fewer runs, scenes, sizes and triangle counts: a couple of minutes on a CPU")
    bench.add_argument("--runs", type=positive_int_argument, metavar="N",
                       help="timed frames per configuration (default 15; with --quick 3)")
    bench.add_argument("--out", required=True, type=Path, metavar="DIR", help="output directory")
    _add_gl_backend(bench)
    bench.set_defaults(run=run_bench)

    hard = commands.add_parser("hardcases", help="the views and settings that stress SSPR, in both encodings",
                               description="Render every hard case (sspr_gl/hardcases.py) in each "
                                           "encoding, measure it against the planar reference and "
                                           "write report.md and results.json.")
    hard.add_argument("--out", required=True, type=Path, metavar="DIR", help="output directory")
    _add_gl_backend(hard)
    hard.set_defaults(run=run_hardcases)

    tuner = commands.add_parser(
        "tune", help="search the SSPR parameters against the planar reference under a time budget",
        description="Search the parameters (optuna TPE, seeded) for the lowest error of the final floor "
                    "against the planar reference over several cameras, under a per-frame budget for the "
                    "reflection; writes best.toml (a preset for sspr render --preset and the viewer), "
                    "report.md, tuning.png and trials.json. Ctrl-C stops and writes the best so far.")
    tuner.add_argument("scene", nargs="?", metavar="SCENE",
                       help="a shipped scene's name or a path to a .toml file; default: default")
    tuner.add_argument("--out", required=True, type=Path, metavar="DIR", help="output directory")
    tuner.add_argument("--size", type=size_argument, default=(1280, 720), metavar="WxH",
                       help="image size in pixels (default 1280x720)")
    views = tuner.add_mutually_exclusive_group()
    views.add_argument("--cameras", type=positive_int_argument, default=5, metavar="N",
                       help="the scene's camera and N - 1 views around it (orbit, height and pitch, "
                            "from --seed; default 5)")
    views.add_argument("--camera-file", type=Path, metavar="FILE",
                       help="a TOML file of [[cameras]] tables (position, target; up, fov_y, near, far "
                            "default to the scene camera's)")
    budget = tuner.add_mutually_exclusive_group()
    budget.add_argument("--budget-ms", type=float, metavar="MS",
                        help="settings whose reflection takes longer per frame are infeasible")
    budget.add_argument("--budget-fraction", type=float, metavar="F",
                        help="a budget relative to the machine: F times the scene pass's time, measured "
                             "in the same run (e.g. 0.5)")
    tuner.add_argument("--trials", type=positive_int_argument, default=100, metavar="N", help="trials (default 100)")
    tuner.add_argument("--params", metavar="a,b,...",
                       help="the parameters to search, comma-separated (default: " + ", ".join(tune.DEFAULT_SEARCH) + ")")
    tuner.add_argument("--seed", type=int, default=0, metavar="N",
                       help="seeds the cameras and the sampler (default 0)")
    tuner.add_argument("--set", action="append", default=[], metavar="name=value", dest="assignments",
                       help="a starting parameter (repeatable); the truth is an ideal mirror in the floor "
                            "with the starting floor look (noise, SSPR intensity, FinalColor)")
    _add_gl_backend(tuner)
    tuner.set_defaults(run=run_tune)

    listing = commands.add_parser("params", help="list the parameters, their defaults and ranges",
                                  description="Print the parameter table (Markdown).")
    listing.set_defaults(run=lambda args: print(params_module.markdown_table()))
    return parser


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
            record["metrics"], heat_map, reference = metrics.against_reference(renderer, frame)
            record["metrics"]["reference"] = "planar reflection at full size"
            outputs["reference.png"] = lambda path: write_png(path, reference.final)
            outputs["error.png"] = lambda path: write_png(path, heat_map)
    finally:
        ctx.release()

    outputs["render.json"] = lambda path: path.write_text(json.dumps(record, indent=2) + "\n")
    if args.dump:
        outputs["buffers.npz"] = lambda path: save_npz(path, frame.buffers)
    write_outputs(args.out, outputs)
    print(f"wrote {', '.join(outputs)} to {args.out}")


def run_bench(args) -> None:
    plan = bench.Plan.make(args.scenes, args.sizes, args.quick, args.runs)
    for name in plan.scenes:
        load_scene(name)  # an unknown or broken scene fails now, not an hour in
    ctx = create_headless_context(args.gl_backend)
    try:
        data = bench.run(ctx, plan)
    finally:
        ctx.release()
    write_outputs(args.out, bench.outputs(data, args.command_line))
    print(f"wrote report.md, results.json, speed_vs_error.png, scaling.png to {args.out}")


def run_hardcases(args) -> None:
    ctx = create_headless_context(args.gl_backend)
    try:
        results = hardcases.run(ctx)
        info = renderer_info(ctx)
    finally:
        ctx.release()
    write_outputs(args.out, hardcases.outputs(results, info, args.command_line))
    print(f"wrote report.md, results.json to {args.out}")


def run_tune(args) -> None:
    scene = load_scene(args.scene)
    start = params_module.parse_assignments(args.assignments, scene.params, Path.cwd())
    if start.method == "planar":
        raise UserError("--set method=planar: the planar method is the reference itself; tune sspr or ssr")
    scene.plane_height(start)
    start.noise_texture_path()
    for flag, value in (("--budget-ms", args.budget_ms), ("--budget-fraction", args.budget_fraction)):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise UserError(f"{flag}: expected a positive number, got {value:g}")
    search = tune.search_specs(None if args.params is None else [n.strip() for n in args.params.split(",")])
    cameras = (tune.read_camera_file(args.camera_file, scene) if args.camera_file
               else tune.sample_cameras(scene.camera, scene.floor.height, args.cameras, args.seed))
    plan = tune.Plan(size=args.size, trials=args.trials, seed=args.seed, search=search,
                     budget_ms=args.budget_ms, budget_fraction=args.budget_fraction)
    ctx = create_headless_context(args.gl_backend)
    try:
        data = tune.run(ctx, scene, start, cameras, plan)
    finally:
        ctx.release()
    write_outputs(args.out, tune.tune_outputs(data, args.command_line))
    settings = data["settings"]
    if data["interrupted"]:
        print(f"interrupted after {len(data['trials'])} trials")
    print(f"best error {settings['best']['error']:.5f} at {settings['best']['cost_ms']:.3f} ms "
          f"(default {settings['default']['error']:.5f} at {settings['default']['cost_ms']:.3f} ms); "
          f"wrote best.toml, report.md, tuning.png, trials.json to {args.out}")


def render_record(scene, frame: Frame, ctx, timer) -> dict:
    return {
        "scene": str(scene.path),
        "size": list(frame.view.size),
        "rt_size": list(frame.reflection_size),
        "params": frame.params.to_json(),
        "plane_y": frame.view.plane_y,
        "camera": dataclasses.asdict(scene.camera),
        "matrices": {"convention": "column vectors: clip = proj @ view @ [x, y, z, 1]",
                     "view": frame.view.view.tolist(), "proj": frame.view.proj.tolist()},
        "renderer": renderer_info(ctx),
        "timing": {"clock": timer.clock, "after": "one warm-up frame", "passes_ms": timer.medians()},
        "triangles": scene.triangle_count,
    }


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser().parse_args(argv)
    args.command_line = shlex.join(["sspr", *argv])
    return exit_status("sspr", lambda: args.run(args))


if __name__ == "__main__":
    sys.exit(main())
