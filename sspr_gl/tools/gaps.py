"""`sspr gaps`: a method's gap to the ceiling over camera poses around each scene.

Each scene is drawn from its camera and from `cameras - 1` poses around it (tune.sample_cameras:
orbited about the target, raised or lowered, pitched; the seed picks them), each a frame of its
own (no temporal history: MEASURED_AS), with the settings that move or hide content on purpose
off (metrics.NOTHING_HIDDEN), and measured against the planar reference and the ceiling
(docs/reference.md, metrics). Each pose gets its gap on the available
pixels, on the edges and the interior, and within the samples and beyond them. Each scene gets
the mean and the worst of those over its poses, and the pooled gap: the ceiling's PSNR minus the
method's over the available pixels of all its poses together. A pose's own gap can be decided by
a dozen texels at a silhouette (docs/design.md, "Within and beyond the samples"); pooled, each
pixel counts once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..frame import Renderer
from ..gl.context import renderer_info
from ..params import Params
from ..scene import Camera, Scene
from . import metrics, report, tune
from .report import markdown_table, table_number

OUTPUTS = (report.REPORT, report.RECORD)
# What every pose is measured with, whatever the scene and the flags say: a frame of its own (a
# history would carry one pose into the next) with nothing hidden.
MEASURED_AS = {**metrics.NOTHING_HIDDEN, "temporal_history": 0.0}
# The parts of the available pixels each pose is scored on: (name, where its scores are in the
# pose's metrics).
PARTS = (("edges", ("classes", "edges")), ("interior", ("classes", "interior")),
         ("within", ("samples", "within")), ("beyond", ("samples", "beyond")))


@dataclass
class GapScene:
    """A scene, the name it is reported by, the parameters it is measured with (its own, `--set`
    over them, MEASURED_AS over those) and its poses."""
    name: str
    scene: Scene
    params: Params
    cameras: list[Camera]


@dataclass
class Plan:
    size: tuple[int, int]
    cameras: int
    seed: int


def gap_scene(name: str, scene: Scene, start: Params, plan: Plan) -> GapScene:
    """The scene measured from `start`, its poses sampled now: a pose no camera may take ends the
    run before it starts (tune.views_around)."""
    return GapScene(name, scene, start.replace(**MEASURED_AS), tune.views_around(scene, plan.cameras, plan.seed))


def run(ctx, scenes: list[GapScene], plan: Plan, command: str, interruption: report.Interruption) -> dict:
    """Every pose of every scene; after Ctrl-C, the poses done so far, marked partial."""
    data = report.run_data("SSPR gap to the ceiling over camera poses", renderer_info(ctx),
                           "none: these are measured for accuracy only", command)
    data |= {"size": list(plan.size), "cameras": plan.cameras, "seed": plan.seed,
             "measured_as": MEASURED_AS, "definitions": metrics.DEFINITIONS, "scenes": []}
    done = 0
    with report.progress(len(scenes) * plan.cameras, "sspr gaps") as bar:
        for measured in scenes:
            renderer = Renderer(ctx, measured.scene)
            poses = []
            for index, camera in enumerate(measured.cameras):
                if interruption.requested:
                    data["partial"] = f"stopped after {done} poses"
                    break
                frame = renderer.render(plan.size, measured.params, camera, dump=True)
                scores, _, _ = metrics.against_reference(renderer, frame)
                poses.append({"pose": index, "position": list(camera.position), "target": list(camera.target),
                              "metrics": scores})
                done += 1
                bar.update()
            if poses:
                data["scenes"].append({"scene": measured.name, "params": measured.params.to_json(), "poses": poses,
                                       "summary": summary(poses)})
            if data["partial"]:
                break
    return data


def summary(poses: list[dict]) -> dict:
    """Over a scene's poses: the mean and worst gap (and the pose of the worst), and the pooled gap,
    on the available pixels and on each of PARTS."""
    whole = [(pose["metrics"]["gap_db"], pose["metrics"]["available_pixels"], pose["metrics"]["rmse_available"],
              pose["metrics"]["ceiling"]["rmse_available"]) for pose in poses]
    result = {"gap": _over_poses(whole, poses)}
    for name, where in PARTS:
        rows = [(part["gap_db"], part["pixels"], part["rmse"], part["ceiling_rmse"])
                for part in (_part(pose["metrics"], where) for pose in poses)]
        result[name] = _over_poses(rows, poses)
    beyond = sum(pose["metrics"]["samples"]["beyond"]["pixels"] for pose in poses)
    available = sum(pose["metrics"]["available_pixels"] for pose in poses)
    result["beyond_fraction"] = beyond / available if available else None
    return result


def _over_poses(rows: list[tuple], poses: list[dict]) -> dict:
    """`rows`: each pose's (gap, pixels, the method's RMSE, the ceiling's) on one part. The mean and
    the worst are over the poses with a gap there (`poses`: where the part has pixels and neither
    the method nor the ceiling is exact); the pooled gap takes every pose's pixels."""
    gaps = [(gap, pose["pose"]) for (gap, *_), pose in zip(rows, poses, strict=True) if gap is not None]
    worst = max(gaps, default=(None, None))
    return {"poses": len(gaps), "mean": float(np.mean([gap for gap, _ in gaps])) if gaps else None,
            "worst": worst[0], "worst_pose": worst[1], "pooled": pooled_gap([row[1:] for row in rows])}


def pooled_gap(rows: list[tuple]) -> float | None:
    """The ceiling's PSNR minus the method's over the pixels of every row together; each row a
    pose's (pixels, the method's RMSE, the ceiling's) on them. None where either is exact or
    there are no pixels."""
    pixels = sum(count for count, _, _ in rows)
    if not pixels:
        return None
    method_mse = sum(count * rmse ** 2 for count, rmse, _ in rows if count) / pixels
    ceiling_mse = sum(count * rmse ** 2 for count, _, rmse in rows if count) / pixels
    if method_mse == 0 or ceiling_mse == 0:
        return None
    return 10.0 * math.log10(method_mse / ceiling_mse)


def report_markdown(data: dict) -> str:
    lines = report.header_lines(data, [
        f"{data['cameras']} poses per scene at {data['size'][0]}x{data['size'][1]} (the scene's camera and "
        f"the views around it `sspr tune` uses, seed {data['seed']}), each a frame of its own, with "
        + ", ".join(f"{name} = {value:g}" for name, value in data["measured_as"].items())
        + "; each measured against the planar reference (docs/reference.md, metrics). *Gap*: the ceiling's "
        "PSNR minus the method's on the available pixels; on the *edges* and the *interior* (two of the "
        "error classes; the third, holes, is in results.json) and *within* and *beyond* the samples. "
        "*Pooled*: over the available pixels of all the scene's poses together; *mean* and *worst*: of "
        "the poses' own gaps (in results.json on every part too), over the poses that have one (none "
        "where the ceiling or the method is exact, \"-\" in the tables as where there are no pixels). "
        "*Ceiling dB*: the ceiling's PSNR on the available pixels; *beyond fraction (share)*: the "
        "fraction of the available pixels beyond the samples (the share of the method's squared error "
        "there)."])
    lines += ["## Over the poses", ""]
    rows = []
    for entry in data["scenes"]:
        s = entry["summary"]
        poses = len(entry["poses"])
        with_gap = s["gap"]["poses"]
        rows.append([entry["scene"], poses if with_gap == poses else f"{poses} ({with_gap} with a gap)",
                     table_number(s["gap"]["pooled"], 2), table_number(s["gap"]["mean"], 2),
                     "-" if s["gap"]["worst"] is None else f"{table_number(s['gap']['worst'], 2)} "
                                                          f"(pose {s['gap']['worst_pose']})",
                     *(table_number(s[name]["pooled"], 2) for name, _ in PARTS),
                     table_number(s["beyond_fraction"], 3)])
    lines += markdown_table(["scene", "poses", "pooled gap dB", "mean gap dB", "worst gap dB",
                             *(f"pooled {name} dB" for name, _ in PARTS), "beyond fraction"], rows, numeric_from=1)
    for entry in data["scenes"]:
        lines += [f"## {entry['scene']}", ""]
        rows = []
        for pose in entry["poses"]:
            m = pose["metrics"]
            rows.append([pose["pose"], report.vector_cell(pose["position"]), report.vector_cell(pose["target"]),
                         table_number(m["holes"], 4), table_number(m["psnr_available"], 1),
                         table_number(m["ceiling"]["psnr_available"], 1), table_number(m["gap_db"], 2),
                         *(table_number(_part(m, where)["gap_db"], 2) for _, where in PARTS),
                         report.beyond_cell(m)])
        lines += markdown_table(["pose", "position", "target", "holes", "PSNR avail", "ceiling dB", "gap dB",
                                 *(f"{name} gap dB" for name, _ in PARTS), "beyond fraction (share)"],
                                rows, numeric_from=3)
    return "\n".join(lines) + "\n"


def _part(scores: dict, where: tuple[str, str]) -> dict:
    """A pose's scores on one of PARTS."""
    for key in where:
        scores = scores[key]
    return scores


def write(directory: Path, data: dict) -> None:
    report.write_report(directory, data, report_markdown(data), figures={}, owned=OUTPUTS)
