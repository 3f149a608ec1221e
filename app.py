"""The interactive viewer's entry point. The viewer itself is not built yet; until it is, this
says how to render headless."""

import sys

if __name__ == "__main__":
    print("sspr-gl's interactive viewer is not built yet. Render headless instead:\n"
          "  .venv/bin/sspr render [SCENE] --out DIR   (SCENE: default, hall, dense or a .toml path)\n"
          "  .venv/bin/sspr render --help              (sizes, camera flags, --set, --dump)")
    sys.exit(0)
