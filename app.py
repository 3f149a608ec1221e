"""The interactive viewer, started from a checkout: `python app.py [SCENE] [flags]` is
`sspr view [SCENE] [flags]` (see `sspr view --help`)."""

import sys

from sspr_gl.cli import main

if __name__ == "__main__":
    sys.exit(main(["view", *sys.argv[1:]]))
