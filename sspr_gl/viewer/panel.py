"""The viewer's imgui panel: a control for every parameter, built from params.SPECS by kind, and
the view, timing, preset, screenshot and scene controls.

Reads: the Viewer (its state, timings and scene names). Writes: parameter edits through
ViewerState.set (the path --set and the tests take), and the Viewer's actions. Ranges, choices
and help texts all come from the Spec; nothing here repeats one.
"""

from __future__ import annotations

import math

from imgui_bundle import imgui, implot

from .. import params as params_module
from .. import resources
from ..errors import UserError
from ..params import SPECS, Spec
from .state import DISPLAY_MODES

PANEL_WIDTH = 340  # the panel is docked to the left edge, full height
PLOT_HEIGHT = 190
LOG_SLIDER_DECADES = 3  # ranges wider than this many decades get a logarithmic slider
GROUP_TITLES = {params_module.REFLECTION: "Reflection method  [reflection]",
                params_module.RENDER: "SSPRRender  [sspr]", params_module.BUMP: "SSPR_Bump  [floor]"}


def draw_panel(viewer):
    height = imgui.get_io().display_size.y
    imgui.set_next_window_pos((0, 0))
    imgui.set_next_window_size((PANEL_WIDTH, height))
    imgui.begin("SSPR viewer", flags=imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize)
    imgui.push_item_width(PANEL_WIDTH * 0.5)
    _scene_section(viewer)
    _display_section(viewer)
    _timings_section(viewer)
    for group in params_module.GROUPS:
        if imgui.collapsing_header(GROUP_TITLES[group], imgui.TreeNodeFlags_.default_open):
            for spec in SPECS.values():
                if spec.group == group:
                    _guarded(viewer, lambda spec=spec: _control(viewer, spec))
            if group == params_module.RENDER:
                _follow_target_height(viewer)
    _files_section(viewer)
    if viewer.message:
        imgui.separator()
        imgui.text_wrapped(viewer.message)
    imgui.pop_item_width()
    imgui.end()


def _guarded(viewer, action):
    """Run a control; a value the parameter refuses becomes the panel's message, not a crash."""
    try:
        action()
    except UserError as error:
        viewer.message = str(error)


def _control(viewer, spec: Spec):
    state = viewer.state
    value = getattr(state.params, spec.name)
    if spec.kind == "float":
        decades = math.log10(spec.high / spec.low) if spec.low > 0 else 0.0
        flags = imgui.SliderFlags_.logarithmic if decades > LOG_SLIDER_DECADES else 0
        changed, value = imgui.slider_float(spec.name, value, spec.low, spec.high, "%.4g", flags)
    elif spec.kind == "int":
        changed, value = imgui.slider_int(spec.name, value, int(spec.low), int(spec.high))
    elif spec.kind == "color":
        changed, value = imgui.color_edit3(spec.name, list(value))
    else:
        choices = _choices(viewer, spec, value)
        changed, index = imgui.combo(spec.name, choices.index(value), [_label(c) for c in choices])
        value = choices[index]
    imgui.set_item_tooltip(spec.doc)
    if changed:
        state.set(spec.name, value)


def _choices(viewer, spec: Spec, value) -> list:
    if spec.kind == "choice":
        return list(spec.choices)
    if spec.kind == "object":
        return [None, *(obj.name for obj in viewer.state.scene.objects)]
    names = resources.shipped_texture_names()  # "texture": shipped names, and a path if one is set
    return names if value in names else [*names, value]


def _label(choice) -> str:
    return "none" if choice is None else str(choice)


def _follow_target_height(viewer):
    """Drag the follow target up and down: the reflection plane goes with it."""
    name = viewer.state.params.follow_target
    if name is None:
        return
    obj = next(obj for obj in viewer.state.scene.objects if obj.name == name)
    changed, height = imgui.drag_float(f"{name} height", obj.base_height, 0.01, format="%.3f")
    imgui.set_item_tooltip("Move the follow target up or down (its lowest point); the plane follows.")
    if changed:
        viewer.move_object(name, height)


def _scene_section(viewer):
    names = viewer.scene_names()
    current = viewer.scene_name()
    changed, index = imgui.combo("scene", names.index(current), names)
    if changed:
        _guarded(viewer, lambda: viewer.switch_scene(names[index]))
    size = viewer.size
    imgui.text(f"{size[0]}x{size[1]}, reflection {viewer.reflection_size[0]}x{viewer.reflection_size[1]}, "
               f"plane y = {viewer.plane_y:.3f}")


def _display_section(viewer):
    state = viewer.state
    modes = state.modes()
    changed, index = imgui.combo("show", modes.index(state.shown_mode), [DISPLAY_MODES[mode] for mode in modes])
    if changed:
        state.set_mode(modes[index])
    imgui.same_line()
    _, viewer.fly = imgui.checkbox("fly (F)", viewer.fly)
    imgui.set_item_tooltip("Orbit: left drag turns about the target, right or middle drag pans, the wheel "
                           "zooms. Fly: WASD moves, Q/E down/up, shift is faster, left drag looks.")


def _timings_section(viewer):
    """A rolling plot of each pass's time and the frame time, titled with the clock they were
    taken with."""
    history = viewer.history
    if not imgui.collapsing_header("Timings", imgui.TreeNodeFlags_.default_open):
        return
    series = history.series()
    brief_clock, _, why = history.clock.partition(" (")
    if implot.begin_plot(f"{brief_clock}##timings", (-1, PLOT_HEIGHT)):
        implot.setup_axes("frame", "ms", implot.AxisFlags_.auto_fit, implot.AxisFlags_.auto_fit)
        implot.setup_legend(implot.Location_.south, implot.LegendFlags_.outside | implot.LegendFlags_.horizontal)
        for name, values in series.items():
            if len(values):
                implot.plot_line(name, values)
        implot.end_plot()
    if why:
        imgui.text_wrapped(f"clock: {history.clock}")
    last = ", ".join(f"{name} {values[-1]:.1f}" for name, values in series.items() if len(values))
    imgui.text_wrapped(f"last frame, ms: {last}")


def _files_section(viewer):
    if not imgui.collapsing_header("Presets and screenshots", imgui.TreeNodeFlags_.default_open):
        return
    _, viewer.preset_path = imgui.input_text("preset file", viewer.preset_path)
    if imgui.button("Save preset"):
        _guarded(viewer, viewer.save_preset)
    imgui.same_line()
    if imgui.button("Load preset"):
        _guarded(viewer, viewer.load_preset)
    imgui.same_line()
    if imgui.button("Reset"):
        viewer.state.reset()
    imgui.set_item_tooltip("Back to the scene file's parameters and camera.")
    _, viewer.screenshot_path = imgui.input_text("screenshot", viewer.screenshot_path)
    if imgui.button("Screenshot (F12)"):
        viewer.request_screenshot()
