"""The one exception type for bad input.

Anything a user can get wrong (a scene file, a flag, a parameter, a missing GL driver) raises
UserError with a message that names the file, key or value at fault. The CLI prints the message
and exits with status 2; it never shows a traceback for these.
"""


class UserError(Exception):
    pass
