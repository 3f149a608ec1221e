"""How a run ends when it does not end well: bad input (exit status 2) and Ctrl-C (130).

Anything a user can get wrong (a scene file, a flag, a parameter, a missing GL driver) raises
UserError with a message that names the file, key or flag at fault. The CLI and the viewer print
the message and exit with status 2 (`exit_status`); they never show a traceback for these. Ctrl-C
ends a run with one line and status 130: a long run (bench, tune, hardcases, gaps) writes what it
finished as a report marked partial and says so (Interrupted); anything else writes nothing.
"""

import sys

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report it


class UserError(Exception):
    pass


def require_file(path, where: str, missing: str) -> None:
    """UserError unless `path` is a regular file, `where` naming what gave it: `missing` where
    nothing is there, that it is not a regular file where something else is (a folder, a device)."""
    found = what_is_at(path, where)
    if found != "file":
        raise UserError(f"{where}: {path} is not a regular file" if found else f"{where}: {missing}")


def what_is_at(path, where: str) -> str | None:
    """"file" where `path` is a regular file, "other" where something else is there, None where
    nothing is; UserError naming `where` where the system cannot look it up (a name longer than
    it allows), which pathlib raises as OSError."""
    try:
        return "file" if path.is_file() else "other" if path.exists() else None
    except OSError as error:
        raise UserError(f"{where}: cannot look up {path}: {error.strerror}") from None


class Interrupted(Exception):
    """Ctrl-C stopped a run that has written a partial report; the message says where."""


def exit_status(program: str, run) -> int:
    """Call `run()`: 0 when it returns, EXIT_BAD_INPUT or EXIT_INTERRUPTED with one line on stderr."""
    try:
        run()
    except UserError as error:
        print(f"{program}: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Interrupted as interrupted:
        print(f"{program}: interrupted: {interrupted}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:
        print(f"{program}: interrupted: nothing written", file=sys.stderr)
        return EXIT_INTERRUPTED
    return 0
