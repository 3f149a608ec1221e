"""The one exception type for bad input.

Anything a user can get wrong (a scene file, a flag, a parameter, a missing GL driver) raises
UserError with a message that names the file, key or value at fault. The CLI and the viewer
print the message and exit with status 2 (`exit_status`); they never show a traceback for these.
"""

import sys

EXIT_BAD_INPUT = 2


class UserError(Exception):
    pass


def exit_status(program: str, run) -> int:
    """Call `run()`; 0 when it returns, EXIT_BAD_INPUT with one line on stderr when it raises UserError."""
    try:
        run()
    except UserError as error:
        print(f"{program}: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0
