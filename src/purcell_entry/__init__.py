"""The ``purcell`` command's first moments, before the package has imported.

Importing :mod:`purcell` (numpy, scipy) takes a few tenths of a second, and the command line turns
signals into one line (:mod:`purcell.cli._safety`) only once it runs. A signal in between would print
a Python traceback, or nothing at all. This module imports nothing heavy: it answers such a signal with
the same line and exit status the command line gives, then hands over to :func:`purcell.cli.main`.
"""

from __future__ import annotations

import os
import signal
import sys

#: The line and the exit status of each signal, as :mod:`purcell.cli._safety` gives them.
_LINES = {
    "SIGINT": ("interrupted", 130),
    "SIGTERM": ("terminated (SIGTERM)", 143),
    "SIGHUP": ("terminated (SIGHUP)", 129),
}


def _early(signum: int, frame: object) -> None:
    """Nothing is written yet: say so in one line and stop."""
    message, status = _LINES[signal.Signals(signum).name]
    os.write(2, f"purcell: error: {message}\n".encode())
    os._exit(status)


def install() -> dict[int, object]:
    """Answer SIGINT, SIGTERM and SIGHUP at once where their handlers are the defaults (a signal the
    caller ignores stays ignored); returns the handlers replaced."""
    replaced: dict[int, object] = {}
    defaults = {"SIGINT": signal.default_int_handler, "SIGTERM": signal.SIG_DFL, "SIGHUP": signal.SIG_DFL}
    for name, default in defaults.items():
        signum = getattr(signal, name, None)
        if signum is not None and signal.getsignal(signum) is default:
            replaced[signum] = default
            signal.signal(signum, _early)
    return replaced


def main() -> int:
    """The ``purcell`` console script: :func:`purcell.cli.main`, with signals answered from the start."""
    replaced = install()
    from purcell.cli import main as run

    try:
        for signum, handler in replaced.items():  # the defaults again: the command line installs its own
            signal.signal(signum, handler)  # type: ignore[arg-type]
        return run()
    except KeyboardInterrupt:  # in the instant before it did
        os.write(2, b"purcell: error: interrupted\n")
        return 130


if __name__ == "__main__":
    sys.exit(main())
