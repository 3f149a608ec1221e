"""The viewer without a window, on the session's EGL context: the panel, the views, parameter
edits through the sliders' own path, resizes, the camera rig. Each frame is a whole viewer frame
(imgui UI included) drawn into the viewer's canvas and read back."""

import weakref

import moderngl
import numpy as np
import pytest
from imgui_bundle import imgui, implot
from support import record_gpu_objects

from sspr_gl.errors import UserError
from sspr_gl.frame import Renderer
from sspr_gl.gl.memory import held_memory
from sspr_gl.gl.readback import read_rgba
from sspr_gl.params import SPECS
from sspr_gl.scene import load_scene
from sspr_gl.tools.ceiling import CeilingReflection
from sspr_gl.viewer import panel
from sspr_gl.viewer.app import Viewer
from sspr_gl.viewer.camera_rig import CameraRig
from sspr_gl.viewer.display import CEILING_FILTER
from sspr_gl.viewer.state import DISPLAY_MODES, ViewerState

SIZE = (800, 300)


class GpuLedger:
    """Every GPU object made through the context from now on, and whether it was released, also
    after its Python object is gone: `unreleased()` counts what holds GPU memory, leaks included."""
    CLASSES = (moderngl.Buffer, moderngl.Texture, moderngl.TextureArray, moderngl.Framebuffer,
               moderngl.Renderbuffer, moderngl.Program, moderngl.ComputeShader, moderngl.VertexArray,
               moderngl.Sampler)  # a Query has no release: moderngl frees it with its context

    def __init__(self, ctx, monkeypatch):
        self.alive = {}   # id -> [released]
        self.gone = []    # [released] of collected objects
        record_gpu_objects(ctx, monkeypatch, self._made)
        for cls in self.CLASSES:
            original = cls.release

            def release(obj, _original=original):
                if id(obj) in self.alive:
                    self.alive[id(obj)][0] = True
                _original(obj)
            monkeypatch.setattr(cls, "release", release)

    def _made(self, _, obj):
        state = self.alive[id(obj)] = [False]
        weakref.finalize(obj, self._collected, id(obj), state)

    def _collected(self, key, state):
        if self.alive.get(key) is state:
            del self.alive[key]
        self.gone.append(state)

    def unreleased(self) -> int:
        return sum(not released for released, in [*self.alive.values(), *self.gone])


@pytest.fixture
def ui():
    imgui.create_context()
    implot.create_context()
    imgui.get_io().set_ini_filename("")
    yield
    implot.destroy_context()
    imgui.destroy_context()


@pytest.fixture
def viewer(ctx, ui):
    made = Viewer(ctx, ViewerState.of(load_scene("default")))
    yield made
    made.release()


def draw(viewer, size=SIZE) -> np.ndarray:
    """One viewer frame; the canvas as float RGB, in GL order (row 0 = bottom)."""
    io = imgui.get_io()
    io.display_size = size
    io.delta_time = 1.0 / 60.0
    imgui.new_frame()
    return read_rgba(viewer.frame(size))[..., :3]


def scene_part(image: np.ndarray) -> np.ndarray:
    """The pixels right of the panel, which is docked to the left edge."""
    return image[:, panel.PANEL_WIDTH + 1:]


def test_final_view_is_the_renderers_final_image_and_the_panel_covers_its_side(viewer, renderers):
    image = draw(viewer)
    truth = renderers("default").render(SIZE).final[..., :3]
    np.testing.assert_array_equal(scene_part(image), scene_part(truth))
    panel_part, truth_panel = image[:, :panel.PANEL_WIDTH], truth[:, :panel.PANEL_WIDTH]
    assert np.abs(panel_part - truth_panel).mean() > 0.05  # the panel is drawn over the scene
    assert (panel_part.max(axis=-1) > 0.8).mean() > 0.01  # with light text on it


def test_every_parameter_has_a_control_with_the_specs_range(viewer, monkeypatch):
    seen = {}
    for widget in ("slider_float", "slider_int", "combo", "color_edit3"):
        original = getattr(imgui, widget)

        def recording(label, *args, _original=original, _widget=widget, **kwargs):
            seen[label] = (_widget, args)
            return _original(label, *args, **kwargs)
        monkeypatch.setattr(imgui, widget, recording)
    draw(viewer)
    kinds = {"float": "slider_float", "int": "slider_int", "color": "color_edit3",
             "choice": "combo", "object": "combo", "texture": "combo"}
    for spec in SPECS.values():
        widget, args = seen[spec.name]
        assert widget == kinds[spec.kind], spec.name
        if spec.kind in ("float", "int"):
            assert args[1:3] == (spec.low, spec.high), spec.name
        if spec.kind == "choice":
            assert args[1] == [str(choice) for choice in spec.choices], spec.name
    assert seen["follow_target"][1][1] == ["none", *(obj.name for obj in viewer.state.scene.objects)]


def test_sspr_intensity_zero_removes_the_reflection(viewer):
    with_reflection = scene_part(draw(viewer))
    viewer.state.set("sspr_intensity", 0.0)
    without = scene_part(draw(viewer))
    viewer.state.set("method", "planar")  # another reflection, also not shown: the same floor
    planar_without = scene_part(draw(viewer))
    np.testing.assert_array_equal(without, planar_without)
    assert (np.abs(with_reflection - without).max(axis=-1) > 0.1).mean() > 0.02


def test_rt_scale_4_blurs_the_reflection(viewer):
    viewer.state.set_mode("reflection")
    images = {}
    for rt_scale in (1, 4):
        viewer.state.set("rt_scale", rt_scale)
        images[rt_scale] = scene_part(draw(viewer))
    reflected = (images[1].max(axis=-1) > 0.02) & (images[4].max(axis=-1) > 0.02)
    assert reflected.mean() > 0.02

    def detail(image):  # mean |Laplacian| where both show a reflection: what a blur takes away
        laplacian = (image[1:-1, 2:] + image[1:-1, :-2] + image[2:, 1:-1] + image[:-2, 1:-1]
                     - 4 * image[1:-1, 1:-1])
        return np.abs(laplacian).sum(axis=-1)[reflected[1:-1, 1:-1]].mean()
    assert detail(images[4]) < 0.5 * detail(images[1])


def test_a_refused_value_leaves_the_parameters_as_they_were(viewer):
    before = viewer.state.params
    for name, value in (("rt_scale", 3), ("fade_vertical", 1.5), ("follow_target", "nothing"),
                        ("noise_texture", "no_such_texture")):
        with pytest.raises(UserError):
            viewer.state.set(name, value)
    assert viewer.state.params == before


@pytest.mark.parametrize("encoding, storage", [("seed", "image"), ("exact", "image"), ("seed", "ssbo")])
def test_hash_view_shows_the_decoded_source_offsets(viewer, encoding, storage):
    viewer.state.set("encoding", encoding)
    viewer.state.set("projection_buffer", storage)
    viewer.state.set_mode("hash")
    image = draw(viewer)
    sources = viewer.renderer.method("sspr").dump()["source"]  # numpy's decode of the same buffer
    rt_h, rt_w = sources.shape[:2]
    ys, xs = np.mgrid[0:SIZE[1], 0:SIZE[0]]
    tx, ty = (2 * xs + 1) * rt_w // (2 * SIZE[0]), (2 * ys + 1) * rt_h // (2 * SIZE[1])  # under each centre
    source = sources[ty, tx]
    keep = np.s_[:, panel.PANEL_WIDTH + 1:]
    filled = source[keep][..., 0] >= 0
    assert filled.mean() > 0.03
    expected = np.stack([np.clip(0.5 + (source[..., 0] - tx) / rt_w, 0, 1),
                         np.clip((source[..., 1] - ty) / rt_h, 0, 1)], axis=-1)[keep]
    np.testing.assert_allclose(image[keep][..., :2][filled], expected[filled], atol=1.5 / 255)
    assert np.all(image[keep][~filled] == 0)


def test_reference_error_and_split_views_against_the_planar_render(viewer, renderers):
    viewer.state.set("rt_scale", 8)  # coarse enough that the reflection differs from the reference
    params = viewer.state.params
    final = renderers("default").render(SIZE, params).final[..., :3]
    reference = renderers("default").render(SIZE, params.replace(method="planar")).final[..., :3]
    viewer.state.set_mode("reference")
    np.testing.assert_array_equal(scene_part(draw(viewer)), scene_part(reference))

    viewer.state.set_mode("split")
    split = draw(viewer)
    middle = SIZE[0] // 2
    left = np.s_[:, panel.PANEL_WIDTH + 1:middle - 1]
    np.testing.assert_array_equal(split[left], final[left])
    np.testing.assert_array_equal(split[:, middle + 1:], reference[:, middle + 1:])

    viewer.state.set_mode("error")
    error = scene_part(draw(viewer))
    differs = np.abs(scene_part(final) - scene_part(reference)).max(axis=-1) > 0.05
    assert differs.mean() > 0.01
    assert error[differs].mean() > 5 * error[~differs].mean()
    viewer.state.set("method", "planar")  # the reference against itself: no error anywhere
    assert scene_part(draw(viewer)).max() < 0.02


def test_ceiling_views_show_the_ceiling_and_its_error_against_the_planar_render(viewer, renderers):
    renderer = renderers("default")
    params = viewer.state.params
    ceiling = CeilingReflection(renderer.ctx, renderer.scene_pass, CEILING_FILTER)
    truth = renderer.render(SIZE, params, method=ceiling).final[..., :3]
    reference = renderer.render(SIZE, params.replace(method="planar")).final[..., :3]
    ceiling.release_targets()
    viewer.state.set_mode("ceiling")
    np.testing.assert_array_equal(scene_part(draw(viewer)), scene_part(truth))

    viewer.state.set_mode("ceiling_error")
    error = scene_part(draw(viewer))
    differs = np.abs(scene_part(truth) - scene_part(reference)).max(axis=-1) > 0.05
    assert 0.001 < differs.mean() < 0.5  # what the main camera never saw (behind the objects) differs
    assert error[differs].mean() > 5 * error[~differs].mean()


def test_leaving_the_ceiling_views_frees_their_memory(viewer):
    def holding():
        display = viewer.display
        ceiling = display.ceiling_method
        return [*held_memory(display), *(held_memory(ceiling) + held_memory(ceiling.mirror) if ceiling else [])]

    draw(viewer, (320, 200))
    assert holding() == []
    viewer.state.set_mode("ceiling_error")
    draw(viewer, (320, 200))
    assert {"reference", "ceiling", "reflection", "targets.depth"} <= {row["name"] for row in holding()}
    viewer.state.set_mode("final")
    draw(viewer, (320, 200))
    assert holding() == []


def test_the_rejection_view_shows_where_a_moved_history_was_cut(viewer):
    assert "rejection" not in viewer.state.modes()  # no history, nothing to reject
    viewer.state.set("temporal_history", 0.9)
    viewer.state.set_mode("rejection")
    first = scene_part(draw(viewer))
    assert first[..., 0].max() > 0.9  # the first frame has no history to use: red where anything shows
    still = scene_part(draw(viewer))
    assert still[..., 0].mean() < 0.2 * first[..., 0].mean()  # a still camera keeps it
    viewer.state.set_mode("final")
    draw(viewer)
    targets = viewer.renderer.method("sspr").targets
    assert targets.rejection is None
    viewer.state.set_mode("rejection")  # showing it again keeps the history that ran meanwhile
    again = scene_part(draw(viewer))
    assert viewer.renderer.method("sspr").targets is targets
    assert again[..., 0].mean() < 0.2 * first[..., 0].mean()


def test_views_the_method_lacks_fall_back_to_the_final_image(viewer):
    viewer.state.set_mode("hash")
    viewer.state.set("method", "ssr")
    assert "hash" not in viewer.state.modes()
    assert viewer.state.shown_mode == "final"
    assert set(viewer.state.modes()) == set(DISPLAY_MODES) - {"hash", "rejection"}


def test_resizing_many_times_keeps_the_gpu_objects_constant(viewer, ctx, monkeypatch):
    ledger = GpuLedger(ctx, monkeypatch)
    # The SSPR's shaders for each RT scale's sample stride (320x200 is a multiple of each) and for
    # a size that no scale divides, compiled once; every kind of target, made once.
    for rt_scale, size in ((1, (320, 200)), (2, (320, 200)), (4, (320, 200)), (8, (320, 200)), (2, (321, 200))):
        viewer.state.set("rt_scale", rt_scale)
        for mode in ("hash", "error", "final"):
            viewer.state.set_mode(mode)
            draw(viewer, size)
    first = ledger.unreleased()
    rng = np.random.default_rng(1)
    for _ in range(25):
        viewer.state.set_mode(rng.choice(["final", "error", "hash", "reflection"]))
        viewer.state.set("rt_scale", int(rng.choice([1, 2, 4, 8])))
        draw(viewer, (int(rng.integers(64, 400)), int(rng.integers(48, 300))))
    viewer.state.set_mode("final")
    draw(viewer, (320, 200))
    assert len(ledger.gone) + len(ledger.alive) > first  # the resizes did re-make targets...
    assert ledger.unreleased() == first                   # ...and released every one they replaced


def test_remade_sspr_targets_release_every_texture_of_their_layout(viewer, ctx, monkeypatch):
    """Each layout holds its own textures (the exact encoding's kept walk, a history's pairs); a
    resize re-makes them and must release all the old ones: itself, not by the collector."""
    monkeypatch.setattr(ctx, "gc_mode", None)
    ledger = GpuLedger(ctx, monkeypatch)
    viewer.state.set("encoding", "exact")
    viewer.state.set("temporal_history", 0.8)
    draw(viewer, (320, 200))
    first = ledger.unreleased()
    for size in ((160, 100), (320, 200)):  # the same RT scale's stride: no shader to compile
        draw(viewer, size)
    assert ledger.unreleased() == first


def test_moving_the_follow_target_moves_the_plane_and_makes_no_gpu_object(viewer, ctx, monkeypatch):
    viewer.state.set("follow_target", "gold_torus")
    draw(viewer)
    base = viewer.plane_y
    made = []
    record_gpu_objects(ctx, monkeypatch, lambda name, _: made.append(name))
    viewer.move_object("gold_torus", base + 0.3)
    moved = draw(viewer)
    assert made == []
    assert viewer.plane_y == pytest.approx(base + 0.3)
    monkeypatch.undo()
    fresh = Renderer(ctx, viewer.state.scene).render(SIZE, viewer.state.params, viewer.state.camera).final
    np.testing.assert_array_equal(scene_part(moved), scene_part(fresh[..., :3]))


def test_camera_rig_orbit_pan_zoom_and_fly():
    camera = load_scene("default").camera
    rig = CameraRig(camera)
    distance = np.linalg.norm(np.subtract(camera.position, camera.target))
    rig.orbit(120, -40)
    assert rig.camera.target == camera.target
    assert np.linalg.norm(np.subtract(rig.camera.position, rig.camera.target)) == pytest.approx(distance)
    assert rig.camera.position != camera.position

    rig = CameraRig(camera)
    rig.zoom(2)
    assert np.linalg.norm(np.subtract(rig.camera.position, camera.target)) == pytest.approx(distance * 0.81)

    rig = CameraRig(camera)
    rig.pan(30, 10, 720)
    shift = np.subtract(rig.camera.position, camera.position)
    np.testing.assert_allclose(np.subtract(rig.camera.target, camera.target), shift)
    assert abs(shift @ camera.forward) < 1e-9  # across the view, not along it

    rig = CameraRig(camera)
    rig.fly(1, 0, 0, 0.5)
    np.testing.assert_allclose(np.subtract(rig.camera.position, camera.position), camera.forward * 1.0)
    rig.look(50, 20)
    np.testing.assert_allclose(rig.camera.position, np.add(camera.position, camera.forward))
    assert not np.allclose(rig.camera.forward, camera.forward)


def test_set_text_parses_like_the_cli_and_reset_restores_the_scene(viewer, tmp_path):
    state = viewer.state
    state.set_text("final_color=0.5,0.25,1", tmp_path)
    state.rig.orbit(100, 0)
    assert state.params.final_color == (0.5, 0.25, 1.0)
    with pytest.raises(UserError):
        state.set_text("rt_scale=three", tmp_path)
    state.reset()
    assert state.params == state.scene.params and state.camera == state.scene.camera


def test_a_saved_preset_loads_back_parameters_and_camera(viewer, tmp_path):
    state = viewer.state
    state.set("rt_scale", 4)
    state.set("final_color", (0.2, 0.4, 0.6))
    state.set("follow_target", "gold_torus")
    state.rig.orbit(80, 30)
    saved_params, saved_camera = state.params, state.camera
    viewer.preset_path = str(tmp_path / "view.toml")
    viewer.save_preset()
    state.reset()
    assert state.params != saved_params
    viewer.load_preset()
    assert state.params == saved_params
    np.testing.assert_allclose(state.camera.position, saved_camera.position)

    (tmp_path / "bad.toml").write_text("[sspr]\nrt_scale = 3\n")
    viewer.preset_path = str(tmp_path / "bad.toml")
    with pytest.raises(UserError):
        viewer.load_preset()
    assert state.params == saved_params


def test_switching_scenes_releases_the_old_renderer(viewer, ctx, monkeypatch, renderers):
    monkeypatch.setattr(ctx, "gc_mode", "auto")  # as the window sets it
    ledger = GpuLedger(ctx, monkeypatch)
    counts = []
    for name in ("hall", "default", "hall", "default"):
        viewer.switch_scene(name)
        image = draw(viewer)
        counts.append(ledger.unreleased())
    assert counts[2:] == counts[:2]
    truth = renderers("default").render(SIZE).final[..., :3]
    np.testing.assert_array_equal(scene_part(image), scene_part(truth))  # nothing in use was collected


def test_only_the_methods_a_view_draws_hold_memory(viewer):
    """Switching method frees the old one's targets; the reference views keep the planar's."""
    def holding():
        return {name for name, method in viewer.renderer.methods.items() if held_memory(method)}

    draw(viewer, (320, 200))
    assert holding() == {"sspr"}
    viewer.state.set_mode("split")
    draw(viewer, (320, 200))
    assert holding() == {"sspr", "planar"}
    viewer.state.set_mode("final")
    viewer.state.set("method", "ssr")
    draw(viewer, (320, 200))
    assert holding() == {"ssr"}
