"""The interactive viewer: `python app.py [SCENE]` opens a window with SSPR and imgui controls.

    python app.py [SCENE] [--size WxH] [--preset FILE] [--set name=value]...
                  [--frames N [--screenshot out.png]]

With --frames it draws N frames in a real window, writes the screenshot (UI included) and exits:
the automated run the tests and CI use under xvfb-run. Bad input ends with one message on stderr
and exit status 2, as the sspr command does.
"""

import argparse
import sys
from pathlib import Path

from sspr_gl import params as params_module
from sspr_gl.cli import positive_int_argument, size_argument
from sspr_gl.errors import exit_status
from sspr_gl.scene import load_scene
from sspr_gl.viewer.state import ViewerState
from sspr_gl.viewer.window import run


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="app.py", description="The sspr-gl viewer (glfw, imgui).")
    parser.add_argument("scene", nargs="?", metavar="SCENE",
                        help="a shipped scene's name (default, hall, dense) or a path to a .toml file")
    parser.add_argument("--size", type=size_argument, default=(1280, 720), metavar="WxH",
                        help="window size in pixels (default 1280x720)")
    parser.add_argument("--preset", type=Path, metavar="FILE",
                        help="start from a preset (parameters and camera, as the viewer saves them)")
    parser.add_argument("--set", action="append", default=[], metavar="name=value", dest="assignments",
                        help="set a parameter (repeatable): " + ", ".join(params_module.SPECS))
    parser.add_argument("--frames", type=positive_int_argument, metavar="N", help="draw N frames, then exit")
    parser.add_argument("--screenshot", type=Path, metavar="PNG",
                        help="with --frames: write the last frame, UI included, to this PNG")
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.screenshot is not None and args.frames is None:
        parser.error("--screenshot needs --frames")
    def view():
        state = ViewerState.of(load_scene(args.scene))
        if args.preset is not None:
            state.load_preset(args.preset)
        for assignment in args.assignments:
            state.set_text(assignment, Path.cwd())
        run(state, args.size, args.frames, args.screenshot)
    return exit_status("app.py", view)


if __name__ == "__main__":
    sys.exit(main())
