"""The ``vimiqp`` command started in a child process, as a terminal starts it.

The child is started by a small Python that gives it SIGINT's default disposition (a
shell without job control starts its background jobs, and so their children, with
SIGINT ignored) and then execs the command, keeping its pid. Not a ``preexec_fn``: that
runs Python in a forked copy of this threaded process, which can deadlock before its
exec (the subprocess docs); one such child, deaf to SIGTERM, is the likeliest cause of a
hung test in CI (stop 36).

Use: ``subprocess.Popen(vimiqp_argv(["plan", FILE]), start_new_session=True)``.
"""

from __future__ import annotations

import sys
from pathlib import Path

VIMIQP = Path(sys.executable).with_name("vimiqp")
_WITH_SIGINT_THEN_EXEC = ("import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
                          "os.execv(sys.argv[1], sys.argv[1:])")


def vimiqp_argv(args: list[str]) -> list[str]:
    """The argument vector that runs ``vimiqp ARGS`` with SIGINT at its default."""
    return [sys.executable, "-c", _WITH_SIGINT_THEN_EXEC, str(VIMIQP), *args]
