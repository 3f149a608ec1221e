"""`sspr tune`: search the SSPR parameters against the planar reference, over many cameras of one
or several scenes, under a per-frame time budget.

Reads: the scenes, the starting parameters (each scene's, with `--set` on top), the cameras
(sampled around each scene's camera, or a TOML list for a single scene). A trial is one value
per searched parameter, the same in every scene: over several scenes that is a search for shared
defaults, and its start and default settings are params.py's defaults (with `--set` for the
start) rather than one scene's. Writes (through tune_outputs): best.toml (a preset,
preset.py's format), report.md, tuning.png (error against cost, Pareto front marked) and
trials.json (every trial's numbers, what the report and the plot are made from).

The objective. For each camera, the truth is the planar reference (metrics.py's ground truth) of
an ideal mirror in the floor as it is drawn (the plane at the floor's height: no follow_target,
no follow_offset) with the *starting* parameters' floor look (noise texture and intensity, SSPR
intensity, FinalColor). A trial's error is the RMSE of its final image against that truth over
the whole floor (metrics.floor_mask), the mean over the cameras: the floor is what the user sees,
so a fade or a stretch that hides a hole is rewarded where the hidden pixels come out closer to
the mirror and punished where it smears. The truth does not follow the trial's floor parameters,
unlike `sspr render --reference` (whose reference shares every parameter with the frame): against
a reference with the trial's own sspr_intensity, 0 would give an error of exactly 0 (both floors
bare), and against one with the trial's own follow_offset, a plane moved far down would too (both
reflections gone). Against the fixed truth, lowering the SSPR intensity wins only where the
reflection is wrong, and moving the plane only where SSPR's own errors call for it.

What is cached and what is drawn per trial. The truth, the floor mask and the scene pass's depth
depend on the camera and the scene's starting parameters only, so they are rendered once per camera
(the planar method ignores the SSPR-only parameters), and so is the reference along the flicker's
dolly. Each trial renders its own frame per camera: every searched parameter changes the reflection
or the floor pass.

The cost. The reflection's per-frame time depends on the discrete choices (rt_scale and the other
"choice" parameters) and hardly on the continuous ones (uniforms of the same dispatches), so it is
measured once per combination of the searched choices, in this run, before the search: per
camera, the median of a few rounds that each time every combination (so that a change of load
falls on all alike), with timing.timer_for's clock (bench.time_frames). A trial's
cost is its combination's, and the constraint only says whether that is within the budget. So
within a run the constraint is a fixed function of the parameters, and the same seed gives the
same trials in any run where the same combinations are within the budget; one within noise of
the budget may change sides between runs, which the report's cost table shows. A relative budget is a fraction
of the scene pass's time measured with the same frames, so it means the same on any machine.

The search: optuna's TPE sampler, seeded, with the budget as each trial's constraint (c-TPE
learns from the infeasible trials too). Floats are searched over
their Spec's range, or its tune_range where the valid range is mostly flat error (follow_offset).
The start and the defaults (start_and_default) are its first two trials (with their discrete choices
moved within the budget where they are over it), so the best is never worse than either, and
the search starts from settings that work. Ctrl-C stops the search; the outputs are written
from the trials finished so far.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import statistics
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import optuna
from matplotlib.figure import Figure

from .. import params as params_module
from ..errors import Interrupted, UserError
from ..frame import Renderer
from ..gl.context import renderer_info
from ..params import SPECS, Params, Spec
from ..preset import preset_toml
from ..scene import Camera, Scene, scene_name
from ..scene.camera import yawed
from ..scene.loader import Table, read_camera, read_toml
from ..timing import time_frames, timer_for
from . import metrics, motion, report
from .report import markdown_table, table_number

TRIALS = "trials.json"
OUTPUTS = ("best.toml", report.REPORT, "tuning.png", TRIALS)

# What the engines' users tune by eye: SSPRRender's RTScale, fades, LR stretch and FollowOffset,
# and SSPR_Bump's noise and SSPR intensity; and this project's choices of how Project works.
DEFAULT_SEARCH = ("rt_scale", "encoding", "projection_buffer", "fade_vertical", "fade_horizontal",
                  "lr_stretch_threshold", "lr_stretch_intensity", "follow_offset", "noise_intensity",
                  "sspr_intensity")
SEARCHABLE_KINDS = ("float", "int", "choice")

# Sampled cameras: orbit about the target's vertical, height above the floor, and view pitch.
ORBIT_DEGREES = 30.0
HEIGHT_FACTORS = (0.6, 1.4)
PITCH_DEGREES = 6.0

# The costs are measured in rounds, every setting in each, so that a change of load on a shared
# machine falls on all of them alike: per round and camera, warm-up frames then timed ones.
COST_ROUNDS = 3
COST_WARMUP_FRAMES = 1
COST_TIMED_FRAMES = 3
# With a flicker weight, each camera's flicker (tools/motion.py) is measured on a dolly this long.
FLICKER_FRAMES = 6


@dataclass(frozen=True)
class Plan:
    size: tuple[int, int]
    trials: int
    seed: int
    search: tuple[Spec, ...]
    budget_ms: float | None = None        # absolute, or
    budget_fraction: float | None = None  # of the scene pass's time
    flicker_weight: float = 0.0           # of the flicker on a short dolly, added to the error


def search_specs(names: list[str] | None) -> tuple[Spec, ...]:
    """The Specs of the parameters to search (`--params`), checked: every one a number or a
    choice, and not `method` (the planar method is the truth itself)."""
    names = list(DEFAULT_SEARCH if names is None else names)
    if not names:
        raise UserError("--params: name at least one parameter")
    specs = []
    for name in names:
        spec = SPECS.get(name)
        if spec is None:
            raise UserError(f"--params: unknown parameter {name!r} (known: {', '.join(SPECS)})")
        if name == "method":
            raise UserError("--params: method cannot be tuned: the planar method is the reference itself")
        if spec.kind not in SEARCHABLE_KINDS:
            raise UserError(f"--params: {name} is of kind {spec.kind}; only numbers and choices can be tuned")
        if spec in specs:
            raise UserError(f"--params: {name} is named twice")
        specs.append(spec)
    return tuple(specs)


def sample_cameras(camera: Camera, floor_height: float, count: int, seed: int) -> list[Camera]:
    """The scene's camera and count - 1 views around it: orbited about the target's vertical,
    raised or lowered, pitched; the same seed gives the same views."""
    rng = np.random.default_rng(seed)
    target = np.asarray(camera.target, float)
    offset = np.asarray(camera.position, float) - target
    cameras = [camera]
    for _ in range(count - 1):
        x, _, z = yawed(offset, rng.uniform(-ORBIT_DEGREES, ORBIT_DEGREES))
        height = floor_height + (camera.position[1] - floor_height) * rng.uniform(*HEIGHT_FACTORS)
        position = (target[0] + x, height, target[2] + z)
        distance = float(np.linalg.norm(target - position))
        target_y = target[1] + math.tan(math.radians(rng.uniform(-PITCH_DEGREES, PITCH_DEGREES))) * distance
        cameras.append(dataclasses.replace(camera, position=tuple(map(float, position)),
                                           target=(float(target[0]), float(target_y), float(target[2]))))
    return cameras


def views_around(scene: Scene, count: int, seed: int) -> list[Camera]:
    """sample_cameras around the scene's camera, where a view no camera may take (past the world's
    limits) is refused naming the scene and the flags that made it."""
    try:
        return sample_cameras(scene.camera, scene.floor.height, count, seed)
    except UserError as error:
        raise UserError(f"{scene_name(scene.path)}: a view around its camera (--cameras {count}, --seed {seed}): "
                        f"{error}") from None


def read_camera_file(path: Path, scene: Scene) -> list[Camera]:
    """[[cameras]] tables, each with the scene file's [camera] keys; the keys a table leaves out
    (up, fov_y, near, far) are the scene camera's."""
    root = read_toml(path)
    entries = root.take("cameras")
    root.finish()
    if not isinstance(entries, list) or not entries:
        raise UserError(f"{path}: cameras: expected one or more [[cameras]] tables")
    base = {"up": scene.camera.up, "fov_y": scene.camera.fov_y, "near": scene.camera.near, "far": scene.camera.far}
    cameras = []
    for index, entry in enumerate(entries):
        where = f"{path}: cameras[{index}]"
        if not isinstance(entry, dict):
            raise UserError(f"{where}: expected a table")
        cameras.append(read_camera(Table({**base, **entry}, where)))
    return cameras


def truth_params(start: Params) -> Params:
    """The truth's parameters for a camera (the module's docstring): an ideal mirror in the floor
    as drawn, with the starting parameters' floor look. The flicker's reference is the same."""
    return start.replace(method="planar", follow_target=None, follow_offset=0.0)


@dataclass(frozen=True)
class TunedScene:
    """One scene of a run: its starting parameters (the scene's, `--set` on top: its floor look
    and every parameter not searched) and its cameras."""
    scene: Scene
    start: Params
    cameras: list[Camera]


@dataclass
class TuningCamera:
    """One tuning camera and what every trial is measured against there."""
    scene: str
    renderer: Renderer
    start: Params
    camera: Camera
    truth: metrics.Truth   # the planar reference, the ceiling and the masks (the floor: what the error is over)
    dolly: motion.PathTruth | None = None  # the reference along the flicker's dolly, with a flicker weight


def start_and_default(scenes: list[Scene], assignments: list[str], search, cwd: Path) -> tuple[dict, dict]:
    """The searched values the search starts from and the defaults it is compared with: one
    scene's own (with `--set` for the start), or over several scenes params.py's defaults."""
    base = scenes[0].params if len(scenes) == 1 else Params()
    start = params_module.parse_assignments(assignments, base, cwd)
    return dict(_searched(start, search)), dict(_searched(base, search))


class Objective:
    def __init__(self, ctx, size, scenes: list[TunedScene], start: dict, default: dict, search: tuple[Spec, ...],
                 flicker_weight: float = 0.0):
        self.size = size
        self.flicker_weight = flicker_weight
        self.start, self.default = start, default
        self.search = search
        # A range that holds the start and the defaults, which begin the search.
        self.ranges = {spec.name: _search_range(spec, [start[spec.name], default[spec.name]])
                       for spec in search if spec.kind != "choice"}
        self.views = []
        for tuned in scenes:
            renderer = Renderer(ctx, tuned.scene)
            reference = truth_params(tuned.start)
            for index, camera in enumerate(tuned.cameras):
                truth = metrics.Truth.of(renderer, size, reference, camera)
                if not truth.floor.any():
                    raise UserError(f"{scene_name(tuned.scene.path)}: camera {index} (position {camera.position}) "
                                    "sees no floor")
                dolly = (motion.PathTruth.of(renderer, size, reference, "dolly", FLICKER_FRAMES, camera)
                         if flicker_weight else None)
                self.views.append(TuningCamera(scene_name(tuned.scene.path), renderer, tuned.start, camera, truth,
                                               dolly))
        self.costs: dict[tuple, list[float]] = {}  # choice values -> reflection ms per camera
        self.scene_pass_ms: float | None = None
        self.budget_ms: float | None = None

    @property
    def choice_specs(self) -> list[Spec]:
        return [spec for spec in self.search if spec.kind == "choice"]

    def choices_of(self, values: dict) -> tuple:
        return tuple(values[spec.name] for spec in self.choice_specs)

    def measure_costs(self, progress, interruption: report.Interruption) -> None:
        """The reflection's time per frame, per camera, for every combination of the searched
        choices (the median of its rounds); and the scene pass's (the median of all) for a
        relative budget."""
        combinations = list(itertools.product(*(spec.choices for spec in self.choice_specs)))
        rounds = {values: [[] for _ in self.views] for values in combinations}
        scene_ms = []
        for _ in range(COST_ROUNDS):
            for values in combinations:
                if interruption.requested:
                    raise Interrupted("before the search began: nothing written")
                choices = dict(zip((spec.name for spec in self.choice_specs), values, strict=True))
                for index, view in enumerate(self.views):
                    times = time_frames(view.renderer, self.size, view.start.replace(**choices), COST_WARMUP_FRAMES,
                                        COST_TIMED_FRAMES, view.camera)
                    rounds[values][index].append(times["reflection_ms"])
                    scene_ms.append(times["passes_ms"]["scene"])
                progress.update()
        self.costs = {values: [statistics.median(ms) for ms in per_camera] for values, per_camera in rounds.items()}
        self.scene_pass_ms = statistics.median(scene_ms)

    def cost_ms(self, values: dict) -> float:
        return statistics.fmean(self.costs[self.choices_of(values)])

    def within_budget(self, values: dict) -> dict:
        """`values`, with its choices moved to the dearest combination within the budget where its
        own is over it: a feasible warm start near the settings the user knows."""
        if self.budget_ms is None or self.cost_ms(values) <= self.budget_ms:
            return values
        feasible = [choices for choices, per_camera in self.costs.items()
                    if statistics.fmean(per_camera) <= self.budget_ms]
        choices = max(feasible, key=lambda choices: statistics.fmean(self.costs[choices]))
        return {**values, **dict(zip((spec.name for spec in self.choice_specs), choices, strict=True))}

    def errors(self, values: dict) -> list[float]:
        """RMSE of the final image against the truth over the floor, per camera, each a first
        frame (no history from the camera before: a history counts through the flicker)."""
        errors = []
        for view in self.views:
            view.renderer.method(view.start.method).reset_history()
            frame = view.renderer.render(self.size, view.start.replace(**values), view.camera)
            error, _ = metrics.rmse_psnr(frame.final, view.truth.reference.final, view.truth.floor)
            errors.append(error)
        return errors

    def flickers(self, values: dict) -> list[float]:
        """Per camera, the flicker on a dolly of FLICKER_FRAMES from it; none without a weight."""
        if not self.flicker_weight:
            return []
        return [motion.measure(view.renderer, self.size, view.start.replace(**values), "dolly", FLICKER_FRAMES,
                               truth=view.dolly)["flicker"] for view in self.views]

    def score(self, errors: list[float], flickers: list[float]) -> float:
        """The objective: the mean error, plus the weighted mean flicker."""
        return statistics.fmean(errors) + (self.flicker_weight * statistics.fmean(flickers) if flickers else 0.0)

    def __call__(self, trial: optuna.Trial) -> float:
        values = {spec.name: self._suggest(trial, spec) for spec in self.search}
        errors, flickers = self.errors(values), self.flickers(values)
        cost_ms = self.cost_ms(values)
        trial.set_user_attr("errors", errors)
        trial.set_user_attr("flickers", flickers)
        trial.set_user_attr("cost_ms", cost_ms)
        if self.budget_ms is not None:
            # 1 over the budget, 0 within (feasible): binary, so that the measured times reach the
            # search only through which settings are within the budget.
            trial.set_constraint("budget", float(cost_ms > self.budget_ms))
        return self.score(errors, flickers)

    def evaluations(self, values: dict) -> list[dict]:
        """Every metric (metrics.evaluate) of the searched `values` against the truth, per camera."""
        rows = []
        for index, view in enumerate(self.views):
            frame = view.renderer.render(self.size, view.start.replace(**values), view.camera, dump=True)
            scores, _ = metrics.evaluate(frame, view.truth)
            rows.append({"scene": view.scene, **scores, "reflection_ms": self.costs[self.choices_of(values)][index]})
        return rows


    def _suggest(self, trial: optuna.Trial, spec: Spec):
        if spec.kind == "choice":
            return trial.suggest_categorical(spec.name, spec.choices)
        if spec.kind == "int":
            return trial.suggest_int(spec.name, *self.ranges[spec.name])
        return trial.suggest_float(spec.name, *self.ranges[spec.name])


def _search_range(spec: Spec, values) -> tuple:
    """The Spec's range, or its tune_range widened to hold `values`."""
    low, high = spec.tune_range or (spec.low, spec.high)
    low, high = min(low, *values), max(high, *values)
    return (int(low), int(high)) if spec.kind == "int" else (low, high)


def run(ctx, scenes: list[TunedScene], start: dict, default: dict, plan: Plan, command: str,
        interruption: report.Interruption) -> dict:
    """Measure the costs, search, and gather what the outputs show. After Ctrl-C the search
    stops once the trial under way is done, and the data says so ("partial")."""
    # The progress bar says what each trial did; optuna's warnings are only of failed trials, and a
    # trial fails only when a second Ctrl-C stops it (any other error ends the run).
    optuna.logging.set_verbosity(optuna.logging.ERROR)
    objective = Objective(ctx, plan.size, scenes, start, default, plan.search, plan.flicker_weight)
    combinations = math.prod(len(spec.choices) for spec in objective.choice_specs)
    with report.progress(combinations * COST_ROUNDS, "sspr tune: costs") as bar:
        objective.measure_costs(bar, interruption)
    budget_ms = objective.budget_ms = (plan.budget_ms if plan.budget_fraction is None
                                       else plan.budget_fraction * objective.scene_pass_ms)
    cheapest = min(statistics.fmean(per_camera) for per_camera in objective.costs.values())
    if budget_ms is not None and cheapest > budget_ms:
        raise UserError(f"budget {budget_ms:.3g} ms per frame: even the cheapest setting takes {cheapest:.3g} ms")

    study = optuna.create_study(direction="minimize", sampler=optuna.samplers.TPESampler(seed=plan.seed))
    for values in dict.fromkeys(tuple(objective.within_budget(v).items()) for v in (start, default)):
        study.enqueue_trial(dict(values))
    with report.progress(plan.trials, "sspr tune") as bar:
        def after_trial(study, trial):
            bar.update()
            if _feasible(trial, budget_ms) and trial.state == optuna.trial.TrialState.COMPLETE:
                bar.set_postfix_str(f"best error {study.best_value:.5f}")
            if interruption.requested:
                study.stop()
        study.optimize(objective, n_trials=plan.trials, callbacks=[after_trial])
    trials = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    feasible = [t for t in trials if _feasible(t, budget_ms)]
    if not feasible:  # the first trials are within the budget, so only Ctrl-C leaves none
        raise Interrupted("before the first trial finished: nothing written")
    best_trial = min(feasible, key=lambda t: (t.value, t.number))
    best = best_trial.params

    data = report.run_data("sspr tune", renderer_info(ctx), timer_for(ctx).clock, command)
    if len(trials) < plan.trials:
        data["partial"] = f"stopped after {len(trials)} of {plan.trials} trials"
    first = scenes[0]
    return {
        **data,
        "scenes": [scene_name(tuned.scene.path) for tuned in scenes],
        "size": list(plan.size),
        "seed": plan.seed,
        "search": [spec.name for spec in plan.search],
        "cameras": [{"scene": view.scene, **dataclasses.asdict(view.camera)} for view in objective.views],
        "scene_pass_ms": objective.scene_pass_ms,
        "budget_ms": budget_ms,
        "budget_fraction": plan.budget_fraction,
        "costs": [{"choices": dict(zip((s.name for s in objective.choice_specs), values, strict=True)),
                   "reflection_ms": ms}
                  for values, ms in objective.costs.items()],
        "flicker_weight": plan.flicker_weight,
        "trials": [{"number": t.number, "params": t.params, "error": t.value, "errors": t.user_attrs["errors"],
                    "flickers": t.user_attrs["flickers"], "cost_ms": t.user_attrs["cost_ms"],
                    "feasible": _feasible(t, budget_ms)} for t in trials],
        "best_trial": best_trial.number,
        "settings": {name: _setting(objective, first.start, values, budget_ms)
                     for name, values in (("best", best), ("start", start), ("default", default))},
        # The first scene's parameters with the best values, seen from its first camera.
        "preset": preset_toml(first.start.replace(**best), first.cameras[0]),
    }


def _setting(objective: Objective, first_start: Params, values: dict, budget_ms: float | None) -> dict:
    """What the report shows of one setting: every metric per camera, rendered once; its error is
    the objective's (the floor RMSE, which metrics.evaluate takes over the same floor mask).
    `params` are the first scene's with the setting's values."""
    cameras = objective.evaluations(values)
    cost_ms = objective.cost_ms(values)
    flickers = objective.flickers(values)
    return {"values": values, "params": first_start.replace(**values).to_json(),
            "error": objective.score([row["rmse_floor"] for row in cameras], flickers), "flickers": flickers,
            "cost_ms": cost_ms, "within_budget": budget_ms is None or cost_ms <= budget_ms, "cameras": cameras}


def _searched(params: Params, search) -> tuple:
    return tuple((spec.name, getattr(params, spec.name)) for spec in search)


def _feasible(trial, budget_ms: float | None) -> bool:
    return budget_ms is None or trial.user_attrs.get("cost_ms", math.inf) <= budget_ms


def pareto_front(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the (cost, error) points no other point beats on both, cheapest first."""
    front, best_error = [], math.inf
    for index in sorted(range(len(points)), key=lambda i: points[i]):
        if points[index][1] < best_error:
            front.append(index)
            best_error = points[index][1]
    return front


SETTINGS = ("best", "start", "default")


def report_markdown(data: dict) -> str:
    settings = data["settings"]
    budget = "none" if data["budget_ms"] is None else f"{data['budget_ms']:.3f} ms per frame" + (
        f" ({data['budget_fraction']:g} x the scene pass's {data['scene_pass_ms']:.3f} ms)"
        if data["budget_fraction"] is not None else "")
    lines = report.header_lines(data, [
        f"Scenes: {', '.join(data['scenes'])} at {data['size'][0]}x{data['size'][1]}, {len(data['cameras'])} cameras, "
        f"{len(data['trials'])} trials, seed {data['seed']}",
        f"Budget: {budget}; scene pass {data['scene_pass_ms']:.3f} ms",
        "Error: RMSE of the final image over the whole floor against the planar reference of a mirror in "
        "the floor with the starting floor look, mean over the cameras"
        + (f", plus {data['flicker_weight']:g} x the mean flicker (tools/motion.py) on a {FLICKER_FRAMES}-frame "
           "dolly from each camera." if data["flicker_weight"] else "."),
        "Cost: the reflection's ms per frame for the setting's discrete choices, measured once in this run: "
        f"per camera the median of {COST_ROUNDS} rounds (each the median of {COST_TIMED_FRAMES} frames) "
        "that each time every setting, then the mean over the cameras."])
    rows = [[f"`{name}`", *(_value(settings[key]["values"][name]) for key in SETTINGS)] for name in data["search"]]
    rows.append(["**error**", *(table_number(settings[key]["error"], 5) for key in SETTINGS)])
    rows.append(["**reflection ms**", *(table_number(settings[key]["cost_ms"], 3) for key in SETTINGS)])
    if data["budget_ms"] is not None:
        rows.append(["**within budget**", *("yes" if settings[key]["within_budget"] else "no" for key in SETTINGS)])
    lines += ["## Settings", "", *markdown_table(["parameter", *SETTINGS], rows)]
    lines += ["## Per camera", "",
              "RMSE floor (the objective), RMSE on the available pixels, coverage of the available pixels, "
              "FLIP, reflection ms.", ""]
    rows = []
    for index, camera in enumerate(data["cameras"]):
        for key in SETTINGS:
            row = settings[key]["cameras"][index]
            rows.append([index, camera["scene"], report.vector_cell(camera["position"]),
                         report.vector_cell(camera["target"]), key,
                         table_number(row["rmse_floor"], 5), table_number(row["rmse_available"], 5),
                         table_number(row["coverage"], 3), table_number(row["flip"], 4),
                         table_number(row["reflection_ms"], 3)])
    lines += markdown_table(["camera", "scene", "position", "target", "setting", "RMSE floor", "RMSE avail",
                             "coverage", "FLIP", "ms"], rows, numeric_from=5)
    rows = [[" ".join(f"{k}={v}" for k, v in cost["choices"].items()) or "(no choice searched)",
             f"{statistics.fmean(cost['reflection_ms']):.3f}"] for cost in data["costs"]]
    lines += ["## Cost of each discrete setting", "",
              *markdown_table(["setting", "reflection ms (mean of cameras)"], rows, numeric_from=1),
              "![error against cost](tuning.png)", ""]
    return "\n".join(lines)


def _value(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return "none" if value is None else str(value)


def plot_tuning(data: dict, path: Path) -> None:
    """Error against cost for every trial; the Pareto front, the budget and the three settings marked."""
    figure = Figure(figsize=(7.5, 4.8))
    axes = figure.subplots()
    trials = data["trials"]
    for feasible, style in ((True, {"color": "C0", "label": "trial"}),
                            (False, {"color": "0.6", "marker": "x", "label": "trial over budget"})):
        chosen = [t for t in trials if t["feasible"] == feasible]
        if chosen:
            axes.scatter([t["cost_ms"] for t in chosen], [t["error"] for t in chosen], s=18, alpha=0.7, **style)
    points = [(t["cost_ms"], t["error"]) for t in trials]
    front = [points[i] for i in pareto_front(points)]
    axes.step([p[0] for p in front], [p[1] for p in front], where="post", color="C3", linewidth=1.2)
    axes.scatter([p[0] for p in front], [p[1] for p in front], s=45, facecolor="none", edgecolor="C3",
                 linewidth=1.2, label="Pareto front")
    for key, marker, color in (("start", "s", "C1"), ("default", "D", "C2"), ("best", "*", "C3")):
        setting = data["settings"][key]
        axes.scatter(setting["cost_ms"], setting["error"], marker=marker, s=120 if key == "best" else 60,
                     color=color, edgecolor="black", linewidth=0.6, zorder=5, label=key)
    if data["budget_ms"] is not None:
        axes.axvline(data["budget_ms"], color="black", linestyle="--", linewidth=1, label="budget")
    report.style_axes(axes, x_log=True, y_log=True, xlabel="reflection ms per frame (log)",
                      ylabel="error: RMSE over the floor, mean of cameras (log)",
                      title=f"sspr tune {', '.join(Path(name).stem for name in data['scenes'])} "
                            f"{data['size'][0]}x{data['size'][1]}: "
                            f"{len(trials)} trials, {len(data['cameras'])} cameras\n{data['device']['GL_RENDERER']}")
    axes.legend(fontsize=8)
    figure.tight_layout()
    report.save_figure(figure, path)


def write(directory: Path, data: dict) -> None:
    """best.toml (a preset), report.md, tuning.png and trials.json (the data but the preset)."""
    record = {key: value for key, value in data.items() if key != "preset"}
    report.write_report(directory, data, report_markdown(data), owned=OUTPUTS, record=(TRIALS, record),
                        figures={"tuning.png": lambda path: plot_tuning(data, path)},
                        extra={"best.toml": lambda path: path.write_text(data["preset"], encoding="utf-8")})
