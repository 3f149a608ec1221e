"""`sspr bench`: speed against error, and how the cost scales.

For every scene and size it times each reflection method at each of its bench settings (every
method in passes.REFLECTION_METHODS, so a new variant is measured as soon as it exists) and
measures its error against the planar reference. Then it measures how the reflection's cost
grows with the triangle count (SSPR's should stay flat, the planar re-render's should grow) and
with the resolution (cost per pixel).

Times are per pass, with the clock that is right for the device (timing.py): warm-up frames
first, then the median of the timed runs. Every report names the device and the clock.
"""

from __future__ import annotations

import datetime
import json
from dataclasses import dataclass
from pathlib import Path

from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter
from tqdm import tqdm

from . import metrics
from .frame import Renderer
from .gl.context import renderer_info
from .passes import REFLECTION_METHODS
from .scene import Camera, Floor, Light, Scene, SceneObject, load_scene, primitives
from .timing import timer_for

FRAME_PASSES = ("scene", "floor")  # every other timed pass belongs to the reflection method


@dataclass(frozen=True)
class Plan:
    scenes: list[str]
    sizes: list[tuple[int, int]]
    warmup: int
    runs: int
    sphere_subdivisions: tuple[int, ...]  # the triangle-count series: 12 spheres at each

    @classmethod
    def make(cls, scenes, sizes, quick: bool, runs: int | None) -> Plan:
        return cls(
            scenes=scenes or (["default", "hall"] if quick else ["default", "hall", "dense"]),
            sizes=sizes or ([(320, 180)] if quick else [(640, 360), (1280, 720)]),
            warmup=1 if quick else 3,
            runs=runs or (3 if quick else 15),
            sphere_subdivisions=(3, 4, 5) if quick else (3, 4, 5, 6),
        )

    @property
    def resolution_series(self) -> list[tuple[int, int]]:
        """A quarter, a half and all of the largest size."""
        width, height = max(self.sizes, key=lambda size: size[0] * size[1])
        return [(max(width // d, 8), max(height // d, 8)) for d in (4, 2, 1)]


def configurations() -> list[dict]:
    """Every reflection method at each of its bench settings."""
    configs = []
    for name, method in REFLECTION_METHODS.items():
        for settings in method.bench_settings:
            label = " ".join([name, *(f"{key}={value}" for key, value in settings.items())])
            configs.append({"label": label, "method": name, "settings": settings})
    return configs


def default_configurations() -> list[dict]:
    """One configuration per method, at the scene's own settings, for the scaling series."""
    return [{"label": name, "method": name, "settings": {}} for name in REFLECTION_METHODS]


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


def time_frames(renderer: Renderer, size, params, warmup: int, runs: int, camera=None) -> dict[str, float]:
    """Median per-pass times of `runs` frames after `warmup` untimed ones; the reflection method's
    share of them, and the whole frame's."""
    for _ in range(warmup):
        renderer.draw(size, params, camera)
    timer = timer_for(renderer.ctx)
    for _ in range(runs):
        renderer.draw(size, params, camera, timer=timer)
    passes = timer.medians()
    return {
        "passes_ms": passes,
        "reflection_ms": sum(ms for name, ms in passes.items() if name not in FRAME_PASSES),
        "frame_ms": sum(passes.values()),
    }


def run(ctx, plan: Plan) -> dict:
    configs = configurations()
    scaling_configs = default_configurations()
    jobs = (len(plan.scenes) * len(plan.sizes) * len(configs)
            + len(plan.sphere_subdivisions) * len(scaling_configs)
            + len(plan.resolution_series) * len(scaling_configs))
    progress = tqdm(total=jobs, desc="sspr bench", unit="config", leave=False, disable=None)  # off when not a TTY
    results, triangle_scaling, resolution_scaling = [], [], []

    for scene_name in plan.scenes:
        renderer = Renderer(ctx, load_scene(scene_name))
        for size in plan.sizes:
            for config in configs:
                progress.set_postfix_str(f"{scene_name} {size[0]}x{size[1]} {config['label']}")
                params = renderer.scene.params.replace(method=config["method"], **config["settings"])
                times = time_frames(renderer, size, params, plan.warmup, plan.runs)
                frame = renderer.render(size, params, dump=True)
                scores, _, _ = metrics.against_reference(renderer, frame)
                results.append({"scene": scene_name, "size": list(size), **config, **times,
                                "rt_size": list(frame.reflection_size), "metrics": scores})
                progress.update()

    for subdivisions in plan.sphere_subdivisions:
        scene = scaling_scene(subdivisions)
        renderer = Renderer(ctx, scene)
        size = min(plan.sizes, key=lambda s: s[0] * s[1])
        for config in scaling_configs:
            progress.set_postfix_str(f"{scene.triangle_count} triangles {config['label']}")
            times = time_frames(renderer, size, scene.params.replace(method=config["method"]), plan.warmup, plan.runs)
            triangle_scaling.append({"triangles": scene.triangle_count, "size": list(size),
                                     "label": config["label"], **times})
            progress.update()

    renderer = Renderer(ctx, load_scene(plan.scenes[0]))
    for size in plan.resolution_series:
        for config in scaling_configs:
            progress.set_postfix_str(f"{size[0]}x{size[1]} {config['label']}")
            times = time_frames(renderer, size, renderer.scene.params.replace(method=config["method"]),
                                plan.warmup, plan.runs)
            pixels = size[0] * size[1]
            resolution_scaling.append({"scene": plan.scenes[0], "size": list(size), "pixels": pixels,
                                       "label": config["label"], **times,
                                       "reflection_ns_per_pixel": times["reflection_ms"] * 1e6 / pixels})
            progress.update()
    progress.close()

    return {
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "device": renderer_info(ctx),
        "clock": timer_for(ctx).clock,
        "warmup_frames": plan.warmup,
        "timed_runs": plan.runs,
        "statistic": "median per pass",
        "reference": "planar reflection at full size",
        "results": results,
        "triangle_scaling": triangle_scaling,
        "resolution_scaling": resolution_scaling,
    }


def _number(value, digits=3) -> str:
    if value is None:
        return "-"
    return f"{value:.{digits}f}" if abs(value) < 1000 else f"{value:.0f}"


def report_markdown(data: dict, command: str) -> str:
    device = data["device"]
    lines = [
        "# sspr bench",
        "",
        f"- Device: {device['GL_RENDERER']} ({device['GL_VERSION']})",
        f"- Clock: {data['clock']}; {data['statistic']} of {data['timed_runs']} runs after "
        f"{data['warmup_frames']} warm-up frames",
        f"- Truth: {data['reference']}; errors on the final image, RMSE/PSNR over the *available* floor "
        "pixels (what a screen-space method can know) and over the whole floor",
        f"- {data['date']}, `{command}`",
        "",
        "## Speed against error",
        "",
        "| scene | size | method | reflection ms | frame ms | coverage | holes | leak | RMSE avail | "
        "PSNR avail | RMSE floor | FLIP | SSIM |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in data["results"]:
        m = row["metrics"]
        lines.append(
            f"| {row['scene']} | {row['size'][0]}x{row['size'][1]} | {row['label']} | "
            f"{_number(row['reflection_ms'], 2)} | {_number(row['frame_ms'], 2)} | {_number(m['coverage'])} | "
            f"{_number(m['holes'])} | {_number(m['leak'])} | {_number(m['rmse_available'], 4)} | "
            f"{_number(m['psnr_available'], 1)} | {_number(m['rmse_floor'], 4)} | {_number(m['flip'], 4)} | "
            f"{_number(m['ssim'])} |")
    lines += ["", "![speed against error](speed_vs_error.png)", "",
              "## Cost as the scene grows", "",
              "| triangles | " + " | ".join(f"{label} ms" for label in _labels(data["triangle_scaling"]))
              + " | scene pass ms |",
              "|---:|" + "---:|" * (len(_labels(data["triangle_scaling"])) + 1)]
    for triangles, rows in _grouped(data["triangle_scaling"], "triangles"):
        lines.append(f"| {triangles} | " + " | ".join(_number(r["reflection_ms"], 2) for r in rows)
                     + f" | {_number(rows[0]['passes_ms']['scene'], 2)} |")
    lines += ["", "## Cost as the resolution grows", "",
              "| size | " + " | ".join(f"{label} ms (ns/pixel)" for label in _labels(data["resolution_scaling"]))
              + " |",
              "|---|" + "---:|" * len(_labels(data["resolution_scaling"]))]
    for _, rows in _grouped(data["resolution_scaling"], "pixels"):
        size = rows[0]["size"]
        lines.append(f"| {size[0]}x{size[1]} | " + " | ".join(
            f"{_number(r['reflection_ms'], 2)} ({_number(r['reflection_ns_per_pixel'], 1)})" for r in rows) + " |")
    lines += ["", "![scaling](scaling.png)", ""]
    return "\n".join(lines)


def _labels(rows):
    return list(dict.fromkeys(row["label"] for row in rows))


def _grouped(rows, key):
    groups = {}
    for row in rows:
        groups.setdefault(row[key], []).append(row)
    return sorted(groups.items())


def plot_speed_vs_error(data: dict, path: Path):
    """One panel per scene and size: each configuration's reflection time against its error on
    the available floor pixels, the Pareto view to tune by (down and left is better)."""
    scenes = list(dict.fromkeys(row["scene"] for row in data["results"]))
    sizes = list(dict.fromkeys(tuple(row["size"]) for row in data["results"]))
    figure = Figure(figsize=(max(4.2 * len(sizes), 7.0), 3.4 * len(scenes) + 0.8))
    panels = figure.subplots(len(scenes), len(sizes), squeeze=False, sharey=True)
    methods = list(REFLECTION_METHODS)
    for row in data["results"]:
        error = row["metrics"]["rmse_available"]
        if error is None:
            continue
        axes = panels[scenes.index(row["scene"])][sizes.index(tuple(row["size"]))]
        axes.scatter(row["reflection_ms"], error, color=f"C{methods.index(row['method'])}", s=40,
                     edgecolor="black", linewidth=0.5, label=row["method"])
        axes.annotate(row["label"].replace(" rt_scale=", " rt").replace(" ssr_", " "),
                      (row["reflection_ms"], error), textcoords="offset points", xytext=(4, 3), fontsize=7)
    for r, scene in enumerate(scenes):
        for c, size in enumerate(sizes):
            axes = panels[r][c]
            axes.set_xscale("log")
            axes.xaxis.set_minor_formatter(NullFormatter())
            axes.set_title(f"{scene} {size[0]}x{size[1]}", fontsize=9)
            axes.grid(True, which="both", alpha=0.3)
            axes.margins(x=0.25, y=0.15)
            if c == 0:
                axes.set_ylabel("RMSE, available pixels", fontsize=8)
            if r == len(scenes) - 1:
                axes.set_xlabel("reflection ms per frame (log)", fontsize=8)
    handles = {label: handle for axes in panels.flat for handle, label in zip(*axes.get_legend_handles_labels())}
    figure.legend(handles.values(), handles.keys(), loc="lower center", ncol=len(handles), fontsize=8)
    figure.suptitle(f"Speed against error (truth: planar reference) on {data['device']['GL_RENDERER']}\n"
                    f"{data['clock']}", fontsize=8)
    figure.tight_layout(rect=(0, 0.04, 1, 1))
    figure.savefig(path, format="png", dpi=100)


def plot_scaling(data: dict, path: Path):
    figure = Figure(figsize=(10, 4))
    by_triangles, by_pixels = figure.subplots(1, 2)
    for label in _labels(data["triangle_scaling"]):
        rows = [r for r in data["triangle_scaling"] if r["label"] == label]
        by_triangles.plot([r["triangles"] for r in rows], [r["reflection_ms"] for r in rows], "o-", label=label)
        rows = [r for r in data["resolution_scaling"] if r["label"] == label]
        by_pixels.plot([r["pixels"] for r in rows], [r["reflection_ms"] for r in rows], "o-", label=label)
    for axes, title, xlabel in ((by_triangles, "reflection cost as the scene grows", "triangles"),
                                (by_pixels, "reflection cost as the resolution grows", "pixels")):
        axes.set_xscale("log")
        axes.set_yscale("log")
        axes.xaxis.set_minor_formatter(NullFormatter())
        axes.set_xlabel(xlabel)
        axes.set_ylabel("ms per frame")
        axes.set_title(title, fontsize=9)
        axes.grid(True, which="both", alpha=0.3)
        axes.legend(fontsize=7)
    figure.suptitle(f"{data['device']['GL_RENDERER']}; {data['clock']}", fontsize=8)
    figure.tight_layout()
    figure.savefig(path, format="png", dpi=110)


def outputs(data: dict, command: str) -> dict:
    """The bench's files, as write_outputs takes them."""
    return {
        "results.json": lambda path: path.write_text(json.dumps(data, indent=2) + "\n"),
        "report.md": lambda path: path.write_text(report_markdown(data, command)),
        "speed_vs_error.png": lambda path: plot_speed_vs_error(data, path),
        "scaling.png": lambda path: plot_scaling(data, path),
    }
