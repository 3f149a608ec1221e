"""`sspr bench`: speed against error, and how the cost scales.

For every scene and size it times each reflection method at each of its bench settings (every
method in passes.REFLECTION_METHODS, so a new variant is measured as soon as it exists),
measures its error against the planar reference and lists the GPU memory it holds; after each
timed SSPR frame it times the bandwidth baseline (tools/bandwidth_baseline.py) at the same RT
size. Then it measures how the reflection's cost grows with the triangle count at every size
(SSPR's should stay flat, the planar re-render's should grow; where they cross), with the
resolution (cost per pixel), and what a frame costs the CPU in Python
(timing.cpu_side_per_frame); and in motion, each setting's flicker along camera paths
(tools/motion.py), with and without a temporal history. Every error is also set beside the
ceiling's (tools/ceiling.py: what no screen-space method can beat from the same colour image),
and a section measures each method
with nothing hidden (metrics.NOTHING_HIDDEN: no bump, fades or stretch), where its gap to the
ceiling and the classes of its error (holes, edges, interior) are its reconstruction's alone.

Times are per pass, with the clock that is right for the device (timing.py): warm-up frames
first, then the median of the timed runs. Every report names the device and the clock.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

from adjustText import adjust_text
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .. import resources
from ..frame import Renderer
from ..gl.context import renderer_info
from ..gl.memory import held_memory
from ..passes import REFLECTION_METHODS
from ..passes.targets import scaled_size
from ..scene import Camera, Floor, Light, Scene, SceneObject, load_scene, primitives
from ..timing import cpu_side_per_frame, time_frames, timer_for
from . import metrics, motion, report
from .bandwidth_baseline import BandwidthBaseline
from .report import markdown_table, table_number

FIGURES = ("speed_vs_error.png", "scaling.png", "flicker_vs_cost.png")
OUTPUTS = (report.REPORT, report.RECORD, *FIGURES)
BASELINE = "bandwidth_baseline"


def setting(method: str, **settings) -> dict:
    """A measured setting: a method and the parameters it changes, labelled by both."""
    return {"label": " ".join([method, *(f"{key}={value}" for key, value in settings.items())]), "method": method,
            "settings": settings}


# The motion section's settings: SSPR at each RT scale without and with a history (and upsampling, jitter),
# and one SSR setting to compare with (the one the issue that asked for the section measured).
MOTION_CONFIGS = [setting("sspr", rt_scale=1), setting("sspr", rt_scale=2), setting("sspr", rt_scale=4),
                  setting("sspr", rt_scale=1, temporal_history=0.8), setting("sspr", rt_scale=2, temporal_history=0.8),
                  setting("sspr", rt_scale=4, temporal_history=0.8),
                  setting("sspr", rt_scale=4, temporal_history=0.8, temporal_upsampling="on"),
                  setting("sspr", rt_scale=4, temporal_history=0.8, temporal_jitter="on"),
                  setting("ssr", rt_scale=2, ssr_stride=4.0)]
MOTION_SIZE = (480, 270)


@dataclass(frozen=True)
class Plan:
    scenes: list[str]
    sizes: list[tuple[int, int]]
    warmup: int
    runs: int
    sphere_subdivisions: tuple[int, ...]  # the triangle-count series: 12 spheres at each
    motion_frames: int                    # per camera path
    motion_size: tuple[int, int]

    @classmethod
    def make(cls, scenes, sizes, quick: bool, runs: int | None) -> Plan:
        return cls(
            scenes=scenes or (["default", "hall"] if quick else resources.shipped_scene_names()),
            sizes=sizes or ([(320, 180)] if quick else [(640, 360), (1280, 720)]),
            warmup=1 if quick else 3,
            runs=runs or (3 if quick else 15),
            sphere_subdivisions=(3, 4, 5) if quick else (3, 4, 5, 6),
            motion_frames=4 if quick else 24,
            motion_size=(sizes or [(320, 180)])[0] if quick else MOTION_SIZE,
        )

    @property
    def cpu_sizes(self) -> list[tuple[int, int]]:
        """The smallest and the largest size: the Python work of a frame should not grow with pixels."""
        by_pixels = sorted(set(self.sizes), key=lambda size: size[0] * size[1])
        return list(dict.fromkeys((by_pixels[0], by_pixels[-1])))

    @property
    def resolution_series(self) -> list[tuple[int, int]]:
        """A quarter, a half and all of the largest size."""
        width, height = max(self.sizes, key=lambda size: size[0] * size[1])
        return [(max(width // d, 8), max(height // d, 8)) for d in (4, 2, 1)]


def configurations() -> list[dict]:
    """Every reflection method at each of its bench settings."""
    return [setting(name, **settings) for name, method in REFLECTION_METHODS.items()
            for settings in method.bench_settings]


def default_configurations() -> list[dict]:
    """One configuration per method, at the scene's own settings, for the scaling series."""
    return [setting(name) for name in REFLECTION_METHODS]


def scaling_scene(subdivisions: int) -> Scene:
    """Twelve icospheres on a floor, 20 * 4**subdivisions triangles each, in the view of a fixed
    camera: the same picture at every triangle count."""
    objects = []
    for index in range(12):
        mesh = primitives.build("sphere", {"radius": 0.5, "subdivisions": subdivisions})
        position = (-3.0 + 2.0 * (index % 4), 0.5, 1.0 - 2.0 * (index // 4))
        objects.append(SceneObject(f"sphere_{index}", mesh.apply_translation(position), (0.7, 0.5, 0.3)))
    return Scene(path=Path(f"<12 spheres, subdivisions {subdivisions}>"),
                 camera=Camera(position=(0.0, 2.5, 7.0), target=(0.0, 0.4, -1.0)),
                 light=Light(direction=(-0.3, -1.0, -0.4)), floor=Floor(), objects=tuple(objects))


def memory_of(renderer: Renderer, method: str) -> dict[str, list[dict]]:
    """The GPU targets of the frame (colour, depth: every method needs them) and those the method
    holds at the size and settings it last ran at."""
    return {"frame": held_memory(renderer.targets), "method": held_memory(renderer.method(method))}


class Stopped(Exception):
    """Ctrl-C asked the run to stop; raised between two measurements."""


def run(ctx, plan: Plan, command: str, interruption: report.Interruption) -> dict:
    """Every section of the bench; after Ctrl-C, the sections done so far, marked partial."""
    data = report.run_data("sspr bench", renderer_info(ctx), timer_for(ctx).clock, command)
    data.update({"warmup_frames": plan.warmup, "timed_runs": plan.runs, "statistic": "median per pass",
                 "reference": "planar reflection at full size", "results": [], "triangle_scaling": [],
                 "nothing_hidden": [], "motion": [], "crossover": [], "resolution_scaling": [], "cpu_side": []})
    configs, scaling_configs = configurations(), default_configurations()
    jobs = (len(plan.scenes) * len(plan.sizes) * len(configs) + len(plan.scenes) * len(_hiding_configs(configs))
            + len(plan.scenes) * len(MOTION_CONFIGS)
            + len(plan.sphere_subdivisions) * len(plan.sizes) * len(scaling_configs)
            + len(plan.resolution_series) * len(scaling_configs)
            + len(plan.cpu_sizes) * len(scaling_configs))
    done = 0
    with report.progress(jobs, "sspr bench") as bar:
        def step(what: str):
            nonlocal done
            if interruption.requested:
                raise Stopped
            if done:
                bar.update()
            done += 1
            bar.set_postfix_str(what)

        try:
            _speed_against_error(ctx, plan, configs, data["results"], step)
            _nothing_hidden(ctx, plan, _hiding_configs(configs), data["nothing_hidden"], step)
            _motion(ctx, plan, data["motion"], step)
            _triangle_scaling(ctx, plan, scaling_configs, data["triangle_scaling"], step)
            data["crossover"] = crossovers(data["triangle_scaling"])
            _resolution_scaling(ctx, plan, scaling_configs, data["resolution_scaling"], step)
            _cpu_side(ctx, plan, scaling_configs, data["cpu_side"], step)
        except Stopped:
            data["partial"] = f"stopped after {done} of {jobs} measurements"
    return data


def _speed_against_error(ctx, plan: Plan, configs, rows: list, step) -> None:
    baseline = BandwidthBaseline(ctx)
    for scene_name in plan.scenes:
        renderer = Renderer(ctx, load_scene(scene_name))
        for size in plan.sizes:
            truth = None  # every configuration changes only how the reflection is made, not the truth
            for config in configs:
                step(f"{scene_name} {size[0]}x{size[1]} {config['label']}")
                params = renderer.scene.params.replace(method=config["method"], **config["settings"])
                rt_size = scaled_size(size, params.rt_scale)
                beside = ({BASELINE: lambda: baseline.run(renderer.targets, rt_size)}
                          if config["method"] == "sspr" else None)
                times = time_frames(renderer, size, params, plan.warmup, plan.runs, beside=beside)
                frame = renderer.render(size, params, dump=True)
                scores, _, truth = metrics.against_reference(renderer, frame, truth)
                rows.append({"scene": scene_name, "size": list(size), **config, **times,
                             "rt_size": list(frame.reflection_size), "metrics": scores,
                             "memory": memory_of(renderer, config["method"])})
    baseline.release()


def _hiding_configs(configs) -> list[dict]:
    """The configurations whose error depends on what they reconstruct: every one but the truth's."""
    return [config for config in configs if config["method"] != "planar"]


def _nothing_hidden(ctx, plan: Plan, configs, rows: list, step) -> None:
    """Each configuration's error with metrics.NOTHING_HIDDEN, at the first size (untimed: the
    settings it turns off are uniforms of the same passes)."""
    size = plan.sizes[0]
    for scene_name in plan.scenes:
        renderer = Renderer(ctx, load_scene(scene_name))
        truth = None
        for config in configs:
            step(f"{scene_name} {size[0]}x{size[1]} {config['label']}, nothing hidden")
            params = renderer.scene.params.replace(method=config["method"], **config["settings"],
                                                   **metrics.NOTHING_HIDDEN)
            frame = renderer.render(size, params, dump=True)
            scores, _, truth = metrics.against_reference(renderer, frame, truth)
            rows.append({"scene": scene_name, "size": list(size), **config, "metrics": scores})


def _motion(ctx, plan: Plan, rows: list, step) -> None:
    """Flicker and error of each motion setting along every camera path (tools/motion.py), and
    its cost at the same size. The reference along each path is drawn once for all settings (the
    planar method ignores what they change)."""
    for scene_name in plan.scenes:
        renderer = Renderer(ctx, load_scene(scene_name))
        truth_params = renderer.scene.params.replace(method="planar")
        truths = {path: motion.PathTruth.of(renderer, plan.motion_size, truth_params, path, plan.motion_frames,
                                            antialiased=True)
                  for path in motion.PATHS}
        for config in MOTION_CONFIGS:
            step(f"{scene_name} motion {config['label']}")
            params = renderer.scene.params.replace(method=config["method"], **config["settings"])
            times = time_frames(renderer, plan.motion_size, params, plan.warmup, plan.runs)
            for path, truth in truths.items():
                measured = motion.measure(renderer, plan.motion_size, params, path, plan.motion_frames, truth=truth)
                rows.append({"scene": scene_name, "size": list(plan.motion_size), **config, **measured,
                             "reflection_ms": times["reflection_ms"], "passes_ms": times["passes_ms"]})


def _triangle_scaling(ctx, plan: Plan, configs, rows: list, step) -> None:
    for subdivisions in plan.sphere_subdivisions:
        scene = scaling_scene(subdivisions)
        renderer = Renderer(ctx, scene)
        for size in plan.sizes:
            for config in configs:
                step(f"{scene.triangle_count} triangles {size[0]}x{size[1]} {config['label']}")
                times = time_frames(renderer, size, scene.params.replace(method=config["method"]),
                                    plan.warmup, plan.runs)
                rows.append({"triangles": scene.triangle_count, "size": list(size), "label": config["label"],
                             **times})


def _resolution_scaling(ctx, plan: Plan, configs, rows: list, step) -> None:
    renderer = Renderer(ctx, load_scene(plan.scenes[0]))
    for size in plan.resolution_series:
        for config in configs:
            step(f"{size[0]}x{size[1]} {config['label']}")
            times = time_frames(renderer, size, renderer.scene.params.replace(method=config["method"]),
                                plan.warmup, plan.runs)
            pixels = size[0] * size[1]
            rows.append({"scene": plan.scenes[0], "size": list(size), "pixels": pixels, "label": config["label"],
                         **times, "reflection_ns_per_pixel": times["reflection_ms"] * 1e6 / pixels})


def _cpu_side(ctx, plan: Plan, configs, rows: list, step) -> None:
    renderer = Renderer(ctx, load_scene(plan.scenes[0]))
    for size in plan.cpu_sizes:
        for config in configs:
            step(f"CPU side {size[0]}x{size[1]} {config['label']}")
            params = renderer.scene.params.replace(method=config["method"])
            for _ in range(plan.warmup):
                renderer.draw(size, params)
            rows.append({"scene": plan.scenes[0], "size": list(size), "label": config["label"],
                         **cpu_side_per_frame(functools.partial(renderer.draw, size, params), plan.runs)})


def crossovers(triangle_scaling: list[dict]) -> list[dict]:
    """Per size: how much SSPR's and the planar re-render's costs grow over the triangle series,
    and the triangle count where SSPR becomes the cheaper one, interpolated between the two
    counts around the change in log-log space (None where it is cheaper from the first count, or
    never in the series: `sspr_cheaper` says which)."""
    crossings = []
    for size in dict.fromkeys(tuple(row["size"]) for row in triangle_scaling):
        def series(label, size=size):
            return sorted((row["triangles"], row["reflection_ms"]) for row in triangle_scaling
                          if row["label"] == label and tuple(row["size"]) == size)
        sspr, planar = series("sspr"), series("planar")
        if not sspr or len(planar) != len(sspr):  # a partial run stopped inside this size
            continue
        triangles = [count for count, _ in sspr]
        gaps = [math.log(p / s) for (_, s), (_, p) in zip(sspr, planar, strict=True)]  # > 0: SSPR cheaper
        crossing = None
        for i in range(1, len(gaps)):
            if gaps[i - 1] <= 0 < gaps[i]:
                t = -gaps[i - 1] / (gaps[i] - gaps[i - 1])
                crossing = math.exp(math.log(triangles[i - 1]) + t * math.log(triangles[i] / triangles[i - 1]))
                break
        crossings.append({
            "size": list(size), "triangles": [triangles[0], triangles[-1]],
            "sspr_growth": sspr[-1][1] / sspr[0][1], "planar_growth": planar[-1][1] / planar[0][1],
            "sspr_cheaper": "from the start" if gaps[0] > 0 else ("never" if crossing is None else "from crossover"),
            "crossover_triangles": crossing,
        })
    return crossings


def per_rt_texel(results: list[dict]) -> list[dict]:
    """The SSPR's (seed encoding, image) ns per RT texel at each RT scale, and its ratio to RT
    scale 1's, per scene and size: a fixed overhead would make the small targets dearer."""
    rows = []
    for (scene, size), group in _grouped_by(results, lambda row: (row["scene"], tuple(row["size"]))):
        costs = {row["settings"]["rt_scale"]: row["reflection_ms"] * 1e6 / (row["rt_size"][0] * row["rt_size"][1])
                 for row in group if row["method"] == "sspr" and set(row["settings"]) == {"rt_scale"}}
        if 1 in costs:
            rows.append({"scene": scene, "size": list(size), "ns_per_texel": costs,
                         "ratio_to_scale_1": {scale: cost / costs[1] for scale, cost in costs.items()}})
    return rows


def _grouped_by(rows, key):
    groups = {}
    for row in rows:
        groups.setdefault(key(row), []).append(row)
    return groups.items()


def _mib(rows) -> str:
    return f"{sum(row['bytes'] for row in rows) / 2**20:.2f}"


def _size(size) -> str:
    return f"{size[0]}x{size[1]}"


def report_markdown(data: dict) -> str:
    lines = report.header_lines(data, [
        f"{data['statistic']} of {data['timed_runs']} runs after {data['warmup_frames']} warm-up frames",
        f"Truth: {data['reference']}; errors on the final image, RMSE/PSNR over the *available* floor pixels "
        "(what a screen-space method can know) and over the whole floor"])
    lines += ["## Speed against error", ""]
    lines += ["With each scene's own settings (its fades, stretch and bump: what a user sees). *Ceiling*: the "
              "PSNR of the ceiling on the same pixels (the best a screen-space method can do from this "
              "colour image); *gap*: the ceiling's PSNR minus the method's.", ""]
    lines += markdown_table(
        ["scene", "size", "method", "reflection ms", "frame ms", "holes", "leak", "RMSE avail", "PSNR avail",
         "ceiling dB", "gap dB", "RMSE floor", "FLIP", "SSIM"],
        ([row["scene"], _size(row["size"]), row["label"], table_number(row["reflection_ms"], 2),
          table_number(row["frame_ms"], 2), *_metric_cells(row["metrics"])] for row in data["results"]),
        numeric_from=3)
    lines += ["![speed against error](speed_vs_error.png)", ""]
    lines += _nothing_hidden_section(data) + _motion_section(data) + _baseline_section(data)
    lines += _memory_section(data) + _triangle_section(data)
    lines += _resolution_section(data) + ["![scaling](scaling.png)", ""] + _cpu_section(data)
    return "\n".join(lines)


def _metric_cells(m: dict) -> list[str]:
    return [table_number(m["holes"]), table_number(m["leak"]), table_number(m["rmse_available"], 4),
            table_number(m["psnr_available"], 1), table_number(m["ceiling"]["psnr_available"], 1),
            table_number(m["gap_db"], 1), table_number(m["rmse_floor"], 4), table_number(m["flip"], 4),
            table_number(m["ssim"])]


def _class_cells(classes: dict) -> list[str]:
    return [f"{table_number(classes[name]['rmse'], 4)} ({table_number(classes[name]['share'], 2)})"
            for name in metrics.ERROR_CLASSES]


def _nothing_hidden_section(data: dict) -> list[str]:
    if not data["nothing_hidden"]:
        return []
    lines = ["## Gap to the ceiling, nothing hidden", "",
             "Each method with " + ", ".join(f"{name} = {value:g}" for name, value in metrics.NOTHING_HIDDEN.items())
             + ": what remains is its reconstruction's. The error on the available pixels split into "
             "holes (left empty), edges (within a few pixels of a step in the truth) and interior, as "
             "RMSE (share of the squared error), and the gap on the edges and on the interior (the "
             "ceiling's PSNR on the same pixels minus the method's); the ceiling's row is the same split of "
             "its own error. "
             "*Within* / *beyond*: the gap on the available pixels whose mirrored point the main view's "
             "samples interpolate, and on the rest (between a surface's last sample and the next surface, "
             "where a method can only extrapolate); *beyond fraction (share)*: the fraction of the available "
             "pixels beyond the samples (the share of the squared error there).", ""]
    rows = []
    for (scene, size), group in _grouped_by(data["nothing_hidden"], lambda row: (row["scene"], tuple(row["size"]))):
        ceiling = group[0]["metrics"]["ceiling"]
        rows.append([scene, _size(size), f"ceiling ({ceiling['filter']})", "-",
                     table_number(ceiling["psnr_available"], 1), "-", "-", "-", "-", "-",
                     report.beyond_cell(group[0]["metrics"], "ceiling_share"), *_class_cells(ceiling["classes"])])
        for row in group:
            m = row["metrics"]
            samples = m["samples"]
            rows.append([scene, _size(size), row["label"], table_number(m["holes"]),
                         table_number(m["psnr_available"], 1), table_number(m["gap_db"], 1),
                         table_number(m["classes"]["edges"]["gap_db"], 1),
                         table_number(m["classes"]["interior"]["gap_db"], 1),
                         table_number(samples["within"]["gap_db"], 1), table_number(samples["beyond"]["gap_db"], 1),
                         report.beyond_cell(m), *_class_cells(m["classes"])])
    return lines + markdown_table(["scene", "size", "method", "holes", "PSNR avail", "gap dB", "edges gap dB",
                                   "interior gap dB", "within gap dB",
                                   "beyond gap dB", "beyond fraction (share)",
                                   *(f"{name} RMSE (share)" for name in metrics.ERROR_CLASSES)],
                                  rows, numeric_from=3) + [""]


def _motion_section(data: dict) -> list[str]:
    if not data["motion"]:
        return []
    first = data["motion"][0]
    lines = ["## Motion: flicker along camera paths", "",
             f"At {_size(first['size'])}, {first['frames']} frames per path from each scene's camera "
             f"(tools/motion.py): a sideways dolly ({motion.DOLLY_STEP:.1%} of the distance to the target per "
             f"frame), an orbit ({motion.ORBIT_DEGREES:g} degrees per frame), a pan ({motion.PAN_DEGREES:g} degrees "
             f"per frame) and a cut half-way through a dolly. *Flicker*: the mean over frames and floor pixels of "
             f"|e_t - e_(t-1)|, RGB summed, where e is the final image minus the planar reference's; *RMSE*: the "
             f"mean of each frame's floor RMSE; *after cut*: the floor RMSE of the frame after the cut (a history "
             f"dropped makes it a fresh frame's); *antialiased*: the same two against the reference drawn at "
             f"{motion.SUPERSAMPLING}x{motion.SUPERSAMPLING} samples a pixel and box-filtered, which does not count "
             f"an edge a history smooths as the flicker the aliased reference's snapping edges make of it. "
             f"ms: the reflection's, at this size.", ""]
    rows = [[row["scene"], row["path"], row["label"], table_number(row["flicker"], 5),
             table_number(row["rmse_floor"], 4), table_number(row.get("rmse_after_cut"), 4),
             table_number(row.get("flicker_antialiased"), 5), table_number(row.get("rmse_floor_antialiased"), 4),
             table_number(row["reflection_ms"], 2)] for row in data["motion"]]
    lines += markdown_table(["scene", "path", "setting", "flicker", "RMSE floor", "after cut", "flicker antialiased",
                             "RMSE antialiased", "reflection ms"], rows, numeric_from=3)
    return lines + ["![flicker against cost](flicker_vs_cost.png)", ""]


def _baseline_section(data: dict) -> list[str]:
    lines = ["## Against the bandwidth baseline", "",
             "The baseline pass reads the depth under each RT texel once and writes one uint per texel, at "
             "the same RT size, after each timed SSPR frame; the SSPR's time is all its passes (clear, "
             "sources, project, pick for the exact encoding, tiles, shown, resolve, temporal with a "
             "history). The target at RT "
             "scale 1: at most 3 times the baseline.", ""]
    rows = [[row["scene"], _size(row["size"]), row["label"], _size(row["rt_size"]),
             table_number(row["reflection_ms"], 2), table_number(row["beside_ms"][BASELINE], 2),
             table_number(row["reflection_ms"] / row["beside_ms"][BASELINE], 2)]
            for row in data["results"] if "beside_ms" in row]
    return lines + markdown_table(["scene", "size", "method", "RT size", "SSPR ms", "baseline ms", "SSPR / baseline"],
                                  rows, numeric_from=4)


def _memory_section(data: dict) -> list[str]:
    """Per size and method, for the first scene (the targets depend on the size, not the scene)."""
    if not data["results"]:
        return []
    first_scene = data["results"][0]["scene"]
    lines = ["## GPU memory", "",
             "What each method holds at each size, read off its moderngl textures and buffers "
             "(texels x components x bytes; driver padding not counted), beside the frame's colour and "
             "depth that every method needs.", ""]
    rows = []
    for row in data["results"]:
        if row["scene"] == first_scene:
            own, frame = row["memory"]["method"], row["memory"]["frame"]
            targets = ", ".join(f"{target['name']} ({target['format']}) {target['bytes']:,} B" for target in own)
            rows.append([_size(row["size"]), row["label"], targets, _mib(own), _mib(frame), _mib(own + frame)])
    return lines + markdown_table(["size", "method", "its targets", "its MiB", "frame MiB", "total MiB"],
                                  rows, numeric_from=3)


def _triangle_section(data: dict) -> list[str]:
    labels = _labels(data["triangle_scaling"])
    lines = ["## Cost as the scene grows", ""]
    rows = [[_size(size), triangles, *(table_number(r["reflection_ms"], 2) for r in group),
             table_number(group[0]["passes_ms"]["scene"], 2)]
            for (size, triangles), group in sorted(_grouped_by(data["triangle_scaling"],
                                                               lambda row: (tuple(row["size"]), row["triangles"])))]
    lines += markdown_table(["size", "triangles", *(f"{label} ms" for label in labels), "scene pass ms"], rows,
                            numeric_from=1)
    lines += ["SSPR time at the most triangles over its time at the fewest (the target: at most 1.15), the "
              "same for the planar re-render, and the triangle count from which SSPR is the cheaper "
              "(log-log interpolation between the measured counts):", ""]
    rows = []
    for row in data["crossover"]:
        low, high = row["triangles"]
        cheaper = {"from crossover": f"from {row['crossover_triangles'] or 0:,.0f} triangles",
                   "from the start": f"at every count (from {low} or fewer)",
                   "never": "never in range"}[row["sspr_cheaper"]]
        rows.append([_size(row["size"]), f"{low}..{high}", table_number(row["sspr_growth"], 2),
                     table_number(row["planar_growth"], 2), cheaper])
    return lines + markdown_table(["size", "triangles", "SSPR growth", "planar growth", "SSPR cheaper than planar"],
                                  rows, numeric_from=2)


def _resolution_section(data: dict) -> list[str]:
    labels = _labels(data["resolution_scaling"])
    lines = ["## Cost as the resolution grows", ""]
    rows = [[_size(group[0]["size"]), *(f"{table_number(r['reflection_ms'], 2)} "
                                        f"({table_number(r['reflection_ns_per_pixel'], 1)})" for r in group)]
            for _, group in sorted(_grouped_by(data["resolution_scaling"], lambda row: row["pixels"]))]
    lines += markdown_table(["size", *(f"{label} ms (ns/pixel)" for label in labels)], rows, numeric_from=1)
    lines += ["SSPR (seed encoding, image) ns per RT texel, and as a multiple of RT scale 1's (the target: "
              "at most 1.5 at scales 2 and 4):", ""]
    rows = []
    for row in per_rt_texel(data["results"]):
        cells = [f"{table_number(row['ns_per_texel'][scale], 1)} ({table_number(row['ratio_to_scale_1'][scale], 2)})"
                 if scale in row["ns_per_texel"] else "-" for scale in (2, 4)]
        rows.append([row["scene"], _size(row["size"]), table_number(row["ns_per_texel"][1], 1), *cells])
    return lines + markdown_table(["scene", "size", "rt_scale 1 ns/texel", "rt_scale 2 ns/texel (x)",
                                   "rt_scale 4 ns/texel (x)"], rows, numeric_from=2)


def _cpu_section(data: dict) -> list[str]:
    lines = ["## CPU side per frame", "",
             "Renderer.draw on warm frames without a timer, under cProfile: Python ms is the time in Python "
             "frames and non-GL C calls (numpy), an upper bound (the profiler's overhead is in it); GL-call ms "
             "is the time inside moderngl's C calls, where a software renderer also runs the GPU work "
             "(its threads also share the CPU with Python, which slows Python at large sizes); function calls "
             "per frame are what no contention changes. The target: Python under 1 ms, no GPU object made, "
             "no shader compiled.", ""]
    rows = [[row["scene"], _size(row["size"]), row["label"], table_number(row["python_ms"], 3),
             table_number(row["gl_calls_ms"], 2), f"{row['calls_per_frame']:.0f}", row["gl_objects_made"],
             row["shaders_compiled"]] for row in data["cpu_side"]]
    return lines + markdown_table(["scene", "size", "method", "Python ms", "GL-call ms", "calls per frame",
                                   "GPU objects made", "shaders compiled"], rows, numeric_from=3)


def _labels(rows):
    return list(dict.fromkeys(row["label"] for row in rows))


def plot_speed_vs_error(data: dict, path: Path):
    """One panel per scene and size: each configuration's reflection time against its error on
    the available floor pixels, the Pareto view to tune by (down and left is better), and the
    ceiling's error as a line no screen-space method can go under."""
    scenes = list(dict.fromkeys(row["scene"] for row in data["results"])) or ["(none measured)"]
    sizes = list(dict.fromkeys(tuple(row["size"]) for row in data["results"])) or [(0, 0)]
    figure = Figure(figsize=(max(5.5 * len(sizes), 7.0), 4.2 * len(scenes) + 0.8))
    FigureCanvasAgg(figure)  # adjustText measures the labels with the canvas's renderer
    # A scene's panels share their error axis; scenes differ too much in error for one axis.
    panels = figure.subplots(len(scenes), len(sizes), squeeze=False, sharey="row")
    methods = list(REFLECTION_METHODS)
    labels: dict[tuple[int, int], list] = {}
    for row in data["results"]:
        error = row["metrics"]["rmse_available"]
        if error is None:
            continue
        at = (scenes.index(row["scene"]), sizes.index(tuple(row["size"])))
        axes = panels[at[0]][at[1]]
        axes.scatter(row["reflection_ms"], error, color=f"C{methods.index(row['method'])}", s=40,
                     edgecolor="black", linewidth=0.5, label=row["method"])
        labels.setdefault(at, []).append(axes.text(row["reflection_ms"], error, _short_label(row["label"]),
                                                   fontsize=6.5))
    for (scene, size), rows in _grouped_by(data["results"], lambda row: (row["scene"], tuple(row["size"]))):
        ceiling = rows[0]["metrics"]["ceiling"]["rmse_available"]
        if ceiling is not None:  # the same truth for every row of a scene and size
            panels[scenes.index(scene)][sizes.index(size)].axhline(ceiling, color="0.4", linestyle="--",
                                                                    linewidth=1, label="ceiling")
    for r, scene in enumerate(scenes):
        for c, size in enumerate(sizes):
            axes = panels[r][c]
            report.style_axes(axes, x_log=bool(data["results"]), title=f"{scene} {_size(size)}",
                              xlabel="reflection ms per frame (log)" if r == len(scenes) - 1 else "",
                              ylabel="RMSE, available pixels" if c == 0 else "")
            axes.margins(x=0.25, y=0.15)
    handles = {label: handle for axes in panels.flat for handle, label in zip(*axes.get_legend_handles_labels(),
                                                                                strict=True)}
    if handles:
        figure.legend(handles.values(), handles.keys(), loc="lower center", ncol=len(handles), fontsize=8)
    figure.suptitle(f"Speed against error (truth: planar reference)\non {report.device_caption(data)}", fontsize=8)
    figure.tight_layout(rect=(0, 0.03, 1, 0.975))
    for (r, c), texts in labels.items():  # after the layout, so that the labels move in their final axes
        adjust_text(texts, ax=panels[r][c], arrowprops={"arrowstyle": "-", "color": "0.5", "linewidth": 0.5})
    report.save_figure(figure, path)


def _short_label(label: str) -> str:
    """A setting's label as a plot's annotation: "sspr rt1 exact" for "sspr rt_scale=1 encoding=exact"."""
    words = label.replace(" rt_scale=", " rt").split()
    return " ".join(word.split("=", 1)[1] if word.startswith(("encoding=", "projection_buffer=", "color_read="))
                    else word.replace("ssr_", "").replace("silhouette_search=", "search ")
                    .replace("temporal_history=", "history ") for word in words)


def plot_flicker_vs_cost(data: dict, path: Path):
    """One panel per camera path: each motion setting's flicker against its reflection time, a
    point per scene (down and left is better)."""
    paths = list(motion.PATHS)
    figure = Figure(figsize=(3.6 * len(paths), 4.0))
    panels = figure.subplots(1, len(paths), squeeze=False)[0]
    labels = [config["label"] for config in MOTION_CONFIGS]
    for row in data["motion"]:
        axes = panels[paths.index(row["path"])]
        axes.scatter(row["reflection_ms"], row["flicker"], color=f"C{labels.index(row['label']) % 10}", s=30,
                     edgecolor="black", linewidth=0.4, label=row["label"])
    for axes, name in zip(panels, paths, strict=True):
        report.style_axes(axes, x_log=bool(data["motion"]), y_log=bool(data["motion"]), title=name,
                          xlabel="reflection ms per frame (log)", ylabel="flicker (log)" if name == paths[0] else "")
    handles = {label: handle for axes in panels for handle, label in zip(*axes.get_legend_handles_labels(),
                                                                           strict=True)}
    if handles:
        figure.legend(handles.values(), handles.keys(), loc="lower center", ncol=4, fontsize=7)
    figure.suptitle(f"Flicker against cost (a point per scene) on {report.device_caption(data)}", fontsize=8)
    figure.tight_layout(rect=(0, 0.12, 1, 1))
    report.save_figure(figure, path)


def plot_scaling(data: dict, path: Path):
    figure = Figure(figsize=(10, 4))
    by_triangles, by_pixels = figure.subplots(1, 2)
    for (label, size), rows in _grouped_by(data["triangle_scaling"], lambda row: (row["label"], tuple(row["size"]))):
        by_triangles.plot([r["triangles"] for r in rows], [r["reflection_ms"] for r in rows], "o-",
                          label=f"{label} {_size(size)}")
    for label in _labels(data["resolution_scaling"]):
        rows = [r for r in data["resolution_scaling"] if r["label"] == label]
        by_pixels.plot([r["pixels"] for r in rows], [r["reflection_ms"] for r in rows], "o-", label=label)
    for axes, title, xlabel, rows in (
            (by_triangles, "reflection cost as the scene grows", "triangles", data["triangle_scaling"]),
            (by_pixels, "reflection cost as the resolution grows", "pixels", data["resolution_scaling"])):
        report.style_axes(axes, x_log=bool(rows), y_log=bool(rows), xlabel=xlabel, ylabel="ms per frame", title=title)
        if rows:
            axes.legend(fontsize=7)
    figure.suptitle(report.device_caption(data), fontsize=8)
    figure.tight_layout()
    report.save_figure(figure, path, dpi=110)


def write(directory: Path, data: dict) -> None:
    report.write_report(directory, data, report_markdown(data), owned=OUTPUTS, figures={
        "speed_vs_error.png": lambda path: plot_speed_vs_error(data, path),
        "scaling.png": lambda path: plot_scaling(data, path),
        "flicker_vs_cost.png": lambda path: plot_flicker_vs_cost(data, path)})
