"""A Ctrl-C that is never lost.

Python turns SIGINT into a KeyboardInterrupt at the next bytecode of the main thread, and code
that runs there can swallow it without a word: an exception raised while C code looks up an
attribute or a dict key for an extension, and clears the error, is gone (a run was seen to go on
for 30 s after a Ctrl-C, its loop untouched). So the command line's handler also records the
request (``install``), and long loops call ``check()`` at their safe points (each generation of a
run, each controller of a plan): a KeyboardInterrupt that was lost is raised again there.
"""

from __future__ import annotations

import signal

_requested = False


def _handler(signum, frame) -> None:
    global _requested
    _requested = True
    raise KeyboardInterrupt


def install() -> None:
    """Take over SIGINT from Python's default handler (one that is ignored, as in a shell's
    background job, stays ignored), and forget any earlier request."""
    global _requested
    _requested = False
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, _handler)


def check() -> None:
    """Raise KeyboardInterrupt if a Ctrl-C came since ``install`` (then forget it)."""
    global _requested
    if _requested:
        _requested = False
        raise KeyboardInterrupt
