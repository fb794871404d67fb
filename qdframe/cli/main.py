"""The ``qdframe`` command line: subcommands come from the registry (kind ``command``).

User errors (a bad recipe, a missing file, a corrupt checkpoint) print one line and exit 2; a
write the machine refuses (no permission, a full or read-only disk) one line and exit 1.
"""

from __future__ import annotations

import argparse
import errno
import sys

from qdframe.runs import interrupts
from qdframe.errors import Interrupted, UserError


def main(argv: list[str] | None = None) -> int:
    from qdframe import __version__
    from qdframe.plugins import load_registry

    parser = argparse.ArgumentParser(prog="qdframe", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"qdframe {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    try:
        registry = load_registry()
    except UserError as exc:
        print(f"qdframe: error: {one_line(str(exc))}", file=sys.stderr)
        return 2
    commands = {}
    for name in registry.names("command"):
        command = registry.get("command", name)
        p = sub.add_parser(name, help=command.help, description=command.help)
        command.add_arguments(p)
        commands[name] = command
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    interrupts.install()
    try:
        return int(commands[args.command].run(args) or 0)
    except UserError as exc:
        print(f"qdframe: error: {one_line(str(exc))}", file=sys.stderr)
        return 2
    except OSError as exc:  # the machine refused a write mid-run: say which file and why
        if not (isinstance(exc, PermissionError) or exc.errno in (errno.ENOSPC, errno.EROFS, errno.EDQUOT)):
            raise
        print(f"qdframe: error: {exc.filename or 'a file'}: cannot be written ({exc.strerror})", file=sys.stderr)
        return 1
    except KeyboardInterrupt as exc:  # a command that leaves something to continue says how
        hint = exc.hint if isinstance(exc, Interrupted) else ""
        print(f"qdframe: interrupted{'; ' + hint if hint else ''}", file=sys.stderr)
        return 130


def one_line(message: str) -> str:
    """A message on one line: its lines joined by '; ', blank ones and indentation dropped."""
    return "; ".join(line.strip() for line in message.splitlines() if line.strip())

