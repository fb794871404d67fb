"""qdframe-hexapod: an 18-DoF pybullet hexapod and its repertoires (a qdframe plugin)."""

import os
import sys


def _import_pybullet_quietly() -> None:
    """Import pybullet once with its build-time banner (printed by C code) sent to /dev/null, so
    that every qdframe command, which loads this plugin, prints only its own output."""
    if "pybullet" in sys.modules:
        return
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        import pybullet  # noqa: F401
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, null):
            os.close(fd)


_import_pybullet_quietly()
