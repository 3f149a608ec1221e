"""The GL backends: OSMesa beside EGL, chosen by --gl-backend or SSPR_GL_BACKEND, and one message
with exit status 2 when a backend is unknown, missing or cannot make the context.

Successful OSMesa and EGL contexts are made in `sspr render` subprocesses: a second context made
in this process would become current in place of the session's."""

import json
import re

import numpy as np
import pytest
from PIL import Image
from support import run_in_process, run_sspr

import sspr_gl.gl.context
import sspr_gl.gl.osmesa
from sspr_gl import cli
from sspr_gl.gl.context import BACKEND_VARIABLE, BACKENDS


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    """The default scene rendered once per backend, with SSPR_GL_BACKEND=osmesa in the environment
    both times: the run without a flag gets OSMesa from the variable, the one with
    --gl-backend egl shows that the flag wins."""
    out = tmp_path_factory.mktemp("backends")
    with pytest.MonkeyPatch.context() as monkeypatch:
        monkeypatch.setenv(BACKEND_VARIABLE, "osmesa")
        for backend, flags in (("osmesa", ()), ("egl", ("--gl-backend", "egl"))):
            result = run_sspr("render", "--out", out / backend, "--size", "128x72", *flags)
            assert result.returncode == 0, result.stderr
    return {backend: (json.loads((out / backend / "render.json").read_text()),
                      np.asarray(Image.open(out / backend / "final.png")))
            for backend in BACKENDS}


def test_render_records_the_backend_it_was_asked_for(renders):
    assert {backend: record["renderer"]["backend"] for backend, (record, _) in renders.items()} == \
        {"egl": "egl", "osmesa": "osmesa"}


def test_osmesa_gives_an_opengl_4_3_core_context(renders):
    """The render ran the SSPR compute passes, so compute shaders and image atomics work; the
    version string says what the context is."""
    record, _ = renders["osmesa"]
    version = record["renderer"]["GL_VERSION"]
    major, minor = map(int, re.match(r"(\d+)\.(\d+)", version).groups())
    assert (major, minor) >= (4, 3) and "Core Profile" in version
    assert set(record["timing"]["passes_ms"]) >= {"sspr_clear", "sspr_project", "sspr_resolve"}


def test_osmesa_renders_the_same_image_as_egl(renders):
    """Zero tolerance, and why it holds: on a machine without a GPU both backends are llvmpipe of
    the same Mesa build (libosmesa6 and libgl1-mesa-dri come from one Debian source package, as
    the equal version strings check), which rasterizes and runs compute deterministically; the
    one order-dependent step, the projection's imageAtomicMin, keeps the minimum in any order.
    A difference would mean the OSMesa context is set up differently (profile, formats)."""
    (egl_record, egl_image), (osmesa_record, osmesa_image) = renders["egl"], renders["osmesa"]
    for key in ("GL_RENDERER", "GL_VERSION"):
        assert osmesa_record["renderer"][key] == egl_record["renderer"][key]
    assert osmesa_image.shape == egl_image.shape == (72, 128, 4)
    assert len(np.unique(egl_image.reshape(-1, 4), axis=0)) > 100  # a real frame, not a blank one
    assert np.array_equal(osmesa_image, egl_image)


@pytest.mark.parametrize("command", [["render"], ["bench"]])
def test_render_and_bench_take_the_backend_flag(command):
    args = cli.build_parser().parse_args([*command, "--out", "out", "--gl-backend", "osmesa"])
    assert args.gl_backend == "osmesa"
    assert cli.build_parser().parse_args([*command, "--out", "out"]).gl_backend is None  # None: the variable


def render_in_process(tmp_path, *flags):
    code, stderr = run_in_process(["render", "--out", str(tmp_path / "out"), "--size", "32x24", *flags])
    assert not (tmp_path / "out").exists()
    assert "Traceback" not in stderr
    return code, stderr


def test_an_unknown_backend_in_the_environment_is_one_message(tmp_path, monkeypatch):
    monkeypatch.setenv(BACKEND_VARIABLE, "vulkan")
    code, stderr = render_in_process(tmp_path)
    assert code == 2 and stderr.count("\n") == 1
    assert "'vulkan'" in stderr and BACKEND_VARIABLE in stderr and "egl, osmesa" in stderr


def test_an_unknown_backend_flag_is_refused(tmp_path):
    code, stderr = render_in_process(tmp_path, "--gl-backend", "vulkan")
    assert code == 2 and "argument --gl-backend: invalid choice: 'vulkan'" in stderr


def test_a_missing_osmesa_library_is_one_message_with_the_install_hint(tmp_path, monkeypatch):
    monkeypatch.setattr(sspr_gl.gl.osmesa, "LIBRARY", "libOSMesa-not-installed.so.8")
    code, stderr = render_in_process(tmp_path, "--gl-backend", "osmesa")
    assert code == 2 and stderr.count("\n") == 1
    assert "libOSMesa-not-installed.so.8" in stderr and "apt-get install -y libosmesa6" in stderr


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_context_the_driver_cannot_make_is_one_message(tmp_path, monkeypatch, backend):
    monkeypatch.setattr(sspr_gl.gl.context, "GL_VERSION", 990)  # OpenGL 9.9: no driver has it
    code, stderr = render_in_process(tmp_path, "--gl-backend", backend)
    assert code == 2 and stderr.count("\n") == 1
    assert f"cannot create an OpenGL 9.9 context through {backend}" in stderr
    assert sspr_gl.gl.context.INSTALL_HINTS[backend] in stderr
