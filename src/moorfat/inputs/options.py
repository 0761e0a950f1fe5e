"""Command-line options checked before a run: numbers in range, output paths that can be written.

:func:`number_option` is an argparse ``type=`` that holds a number against a
:class:`moorfat.inputs.schema.Field` (the schema's range rule, one line on failure);
:func:`check_output_path` tells whether an output directory or file can be created.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any, Callable

from ..errors import Problem
from .schema import Field, check_value

__all__ = ["number_option", "check_output_path"]


def number_option(*, low: float | None = None, high: float | None = None, low_open: bool = False,
                  integer: bool = False, what: str = "a number") -> Callable[[str], float]:
    """An argparse ``type=`` that accepts a finite number in range, else one clear line.

    Parameters
    ----------
    low, high : float, optional
        Bounds.
    low_open : bool
        Exclude ``low``.
    integer : bool
        Accept integers only.
    what : str
        What is allowed, with the unit (``"a positive diameter [m]"``).
    """
    field = Field("integer" if integer else "number", allowed=what, low=low, high=high, low_open=low_open)

    def parse(text: str) -> float:
        try:
            value: Any = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
        problem = check_value(value, field, key="")
        if problem is not None:
            raise argparse.ArgumentTypeError(f"must be {what} ({field.range_text()}), got {text!r}")
        return value

    parse.__name__ = what
    return parse


def check_output_path(path: str | os.PathLike, *, key: str = "--out", directory: bool = True) -> list[Problem]:
    """Whether an output directory (or file) can be created and written, before a run starts."""
    p = Path(path)
    target = p if directory else p.parent
    probe = target
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if directory and p.exists() and not p.is_dir():
        return [Problem("exists and is not a directory", key, str(path), "output-path")]
    if not directory and p.is_dir():
        return [Problem("is a directory, not a file", key, str(path), "output-path")]
    if not probe.is_dir():
        return [Problem(f"cannot be created: {str(probe)!r} is not a directory", key, str(path), "output-path")]
    if not os.access(probe, os.W_OK | os.X_OK):
        return [Problem(f"cannot be created: no write permission in {str(probe)!r}", key, str(path), "output-path")]
    return []
