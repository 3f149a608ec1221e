"""Installed as a user installs it: the wheel, outside the checkout. An editable install maps the
whole source tree and hides a module or a data file the wheel would leave out; this test does not."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The wheel built from this checkout and installed into a folder of its own; the
    environment that makes Python import it from there, and a working directory outside the
    checkout."""
    base = tmp_path_factory.mktemp("install")
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                            "--disable-pip-version-check", "-q", "-w", str(base / "dist"), str(ROOT)],
                           capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stderr
    [wheel] = (base / "dist").glob("*.whl")
    target = base / "site"
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--disable-pip-version-check", "-q",
                           "--target", str(target), str(wheel)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    env = {**os.environ, "PYTHONPATH": str(target)}
    work = base / "elsewhere"
    work.mkdir()
    return {"wheel": wheel, "target": target, "env": env, "cwd": work}


def run(installed, *args, **kwargs):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=installed["env"],
                          cwd=installed["cwd"], timeout=300, **kwargs)


def test_the_wheel_holds_every_module_shader_and_scene_file(installed):
    names = set(zipfile.ZipFile(installed["wheel"]).namelist())
    tracked = subprocess.run(["git", "ls-files", "sspr_gl", "glsl", "scenes"], capture_output=True, text=True,
                             cwd=ROOT, check=True).stdout.split()
    expected = {path if path.startswith("sspr_gl/") else f"sspr_gl/{path}" for path in tracked
                if not path.endswith(".md")}
    assert expected - names == set(), "the wheel leaves these out"


def test_the_installed_package_renders_from_another_directory(installed):
    where = run(installed, "-c", "import sspr_gl; print(sspr_gl.__file__)")
    assert where.returncode == 0, where.stderr
    assert Path(where.stdout.strip()).is_relative_to(installed["target"]), "imported from the checkout, not the wheel"
    done = run(installed, "-m", "sspr_gl", "render", "hall", "--out", "out", "--size", "64x36", "--reference")
    assert done.returncode == 0, done.stderr
    with Image.open(installed["cwd"] / "out" / "final.png") as final:
        assert final.size == (64, 36)


def test_the_installed_sspr_command_runs(installed):
    done = subprocess.run([str(installed["target"] / "bin" / "sspr"), "params"], capture_output=True, text=True,
                          env=installed["env"], cwd=installed["cwd"], timeout=120)
    assert done.returncode == 0, done.stderr
    assert "| `rt_scale` |" in done.stdout


def readme_python_example() -> str:
    text = README.read_text()
    start = text.index("```python\n") + len("```python\n")
    return text[start:text.index("```", start)]


def test_the_readme_api_example_runs_against_the_installed_package(installed):
    example = readme_python_example()
    assert "from sspr_gl import" in example
    assert len([line for line in example.splitlines() if line.strip()]) <= 6
    done = run(installed, "-c", example + "\nassert frame.final.shape == (360, 640, 4)\n")
    assert done.returncode == 0, done.stderr


def test_sspr_view_opens_the_viewer_from_the_installed_package(installed, tmp_path):
    import shutil
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        pytest.fail("xvfb-run is missing: ./setup.sh installs it (Debian package xvfb)")
    shot = tmp_path / "view.png"
    done = subprocess.run([xvfb, "-a", "-s", "-screen 0 1024x768x24", str(installed["target"] / "bin" / "sspr"),
                           "view", "hall", "--size", "480x270", "--frames", "2", "--screenshot", str(shot)],
                          capture_output=True, text=True, env=installed["env"], cwd=installed["cwd"], timeout=180)
    assert done.returncode == 0, done.stderr
    with Image.open(shot) as image:
        assert image.size == (480, 270)


def test_a_checkout_runs_with_nothing_installed(tmp_path):
    """`python app.py` and `python -m sspr_gl` from a checkout find its shaders and scenes without
    the editable install's mapping of glsl/ and scenes/ (-S: no site, so no .pth file runs; the
    dependencies come from PYTHONPATH)."""
    import site
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(site.getsitepackages())}
    done = subprocess.run([sys.executable, "-S", "-m", "sspr_gl", "render", "default", "--out", str(tmp_path),
                           "--size", "64x36"], capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "final.png").is_file()
