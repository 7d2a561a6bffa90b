"""The one exception type the command line turns into a one-line error and exit code 2."""

from __future__ import annotations

EXIT_USER_ERROR = 2


class RicecalError(Exception):
    """Bad input or a failed external step, reported to the user as one line.

    The message must name the file, field or run it is about.
    """
