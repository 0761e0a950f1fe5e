"""The ``moorfat`` command line.

Each sub-command lives in its own module under :mod:`moorfat.commands` with a
``register(subparsers)`` function that adds its parser and sets ``func`` (called with the
parsed arguments, returns the exit status). Bad input prints one line and exits with 2;
``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

from . import __version__
from .errors import InputError, SimulationError

#: Sub-command modules in :mod:`moorfat.commands`, in the order ``--help`` lists them.
COMMANDS = [
    "demo",
    "simulate",
    "examples",
    "fatigue",
    "site",
    "site-fatigue",
    "study",
    "spectrum",
    "report",
    "bench",
]


def build_parser() -> argparse.ArgumentParser:
    """Return the top-level argument parser with every sub-command registered."""
    parser = argparse.ArgumentParser(
        prog="moorfat",
        description="Mooring fatigue and extreme loads of taut-moored wave energy converters.",
    )
    parser.add_argument("--version", action="version", version=f"moorfat {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks and debug logging")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"moorfat.commands.{name.replace('-', '_')}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``moorfat`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.debug else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (InputError, SimulationError, FileNotFoundError, ValueError) as exc:
        if args.debug:
            raise
        print(f"moorfat {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"moorfat {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`, which stopped reading
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
