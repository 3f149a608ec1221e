#!/usr/bin/env bash
# Set up sspr-gl on Debian or Ubuntu: Mesa's headless GL drivers (EGL, and OSMesa for
# --gl-backend osmesa; llvmpipe when there is no GPU), what the viewer's window needs (GLX, the X
# libraries glfw loads, Xvfb for its tests and for CI), a virtual environment in .venv, and
# sspr-gl installed into it with its test extras.
# Safe to run again: it installs only what is missing.
set -euo pipefail
cd "$(dirname "$0")"

packages=(libegl1 libegl-mesa0 libgl1-mesa-dri libosmesa6)
# The viewer: GLX (libgl1, libglx-mesa0), the X libraries imgui_bundle's libglfw links or loads,
# and xvfb-run (xvfb, xauth) for a window without a display.
packages+=(libgl1 libglx-mesa0 libx11-6 libx11-xcb1 libxext6 libxrandr2 libxi6 libxcursor1
           libxinerama1 libxrender1 libxxf86vm1 xvfb xauth)
if ! python3 -c 'import ensurepip, venv' 2>/dev/null; then
    packages+=(python3-venv)
fi
command -v python3 >/dev/null || packages+=(python3)
missing=()
for package in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    echo "setup: installing ${missing[*]}"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
    || { echo "setup: sspr-gl needs Python 3.11 or newer (tomllib); python3 is $(python3 --version)" >&2; exit 1; }
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e '.[test]'
