"""The ``moorfat`` command line.

Each sub-command lives in its own module under :mod:`moorfat.cli` with a
``register(subparsers)`` function that adds its parser and sets ``func`` (called with the
parsed arguments, returns the exit status).

Exit statuses (:mod:`moorfat.errors`): 0 done; 1 done but some records failed
(``site-fatigue``); 2 bad input, one line on stderr naming the file or option, the key,
the value and what is allowed (every :class:`~moorfat.errors.InputError`, and bad
command-line syntax); 3 an internal error, a bug in moorfat ("please report it"); 130
interrupted. ``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

from .. import __version__
from ..errors import EXIT_BUG, EXIT_INPUT, EXIT_INTERRUPTED, InputError

#: Sub-command modules in :mod:`moorfat.cli`, in the order ``--help`` lists them.
COMMANDS = [
    "demo",
    "simulate",
    "examples",
    "fatigue",
    "extremes",
    "site",
    "site-fatigue",
    "study",
    "optimise",  # issue 23
    "spectrum",
    "report",
    "bench",
]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (exit status 2)."""

    def error(self, message: str):  # noqa: D102 - argparse API
        self.exit(EXIT_INPUT, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)\n")

    def _get_values(self, action, arg_strings):
        # `--opt=--` reaches the option as an empty list (argparse drops the "--"), never
        # through its type check: refuse it here
        if action.option_strings and action.nargs is None and arg_strings == ["--"]:
            self.error(f"argument {'/'.join(action.option_strings)}: expected a value, got '--'")
        return super()._get_values(action, arg_strings)


def use_file_backend() -> None:
    """Draw figures for files: select matplotlib's non-interactive ``Agg`` backend.

    Called by every command that writes a plot (``--plot``) before it draws: the plot
    functions (:mod:`moorfat.report.plots`) never choose a backend themselves.
    """
    import matplotlib

    matplotlib.use("Agg")


def build_parser() -> argparse.ArgumentParser:
    """Return the top-level argument parser with every sub-command registered."""
    parser = _Parser(
        prog="moorfat",
        description="Mooring fatigue and extreme loads of taut-moored wave energy converters.",
    )
    parser.add_argument("--version", action="version", version=f"moorfat {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks and debug logging")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"moorfat.cli.{name.replace('-', '_')}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``moorfat`` console script; returns the exit status.

    Bad input (:class:`~moorfat.errors.InputError`, bad options) prints one line and
    returns 2; any other exception is a bug: one line saying so, status 3 (``--debug``
    re-raises it with its traceback).
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version and usage errors (already printed)
        return int(exc.code or 0) if not isinstance(exc.code, str) else EXIT_INPUT
    logging.basicConfig(level=logging.DEBUG if args.debug else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_INPUT
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        if args.debug:
            raise
        print(f"moorfat {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print(f"moorfat {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # output piped into e.g. `head`, which stopped reading
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as exc:  # noqa: BLE001 - anything else is a bug in moorfat, and says so
        if args.debug:
            raise
        text = " ".join(f"{type(exc).__name__}: {exc}".split())[:300]
        print(f"moorfat {args.command}: internal error ({text}); this is a bug in moorfat, please report it "
              f"(rerun with `moorfat --debug {args.command} ...` for the traceback)", file=sys.stderr)
        return EXIT_BUG


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
