"""The one exception type of bad input, and the exit statuses of the command line.

Contract
--------
Every problem with what a user gave (a file, a key of it, a command-line option, a value
passed to a public function) raises :class:`InputError`, which carries where the value
came from (``source``: file or option), the dotted ``key``, the ``value`` and the
``rule`` it broke, with a message saying what is allowed. The command line prints its
one line and exits with :data:`EXIT_INPUT` (2).

:class:`SimulationError` (the time integration ran away) is an :class:`InputError` too:
the inputs asked for a record the integrator cannot follow; its message names the time,
the state and the key to change.

Any other exception escaping the library is a bug in moorfat, never the user's mistake:
the command line says so ("internal error ... please report it") and exits with
:data:`EXIT_BUG` (3); ``moorfat --debug`` shows the traceback.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

#: Exit status of a run that finished.
EXIT_OK = 0
#: Exit status when a run finished but some of its records failed (``site-fatigue``).
EXIT_FAILED_RECORDS = 1
#: Exit status of bad input: one line on stderr naming the file, key, value and rule.
EXIT_INPUT = 2
#: Exit status of an internal error (a bug in moorfat): please report it.
EXIT_BUG = 3
#: Exit status after Ctrl-C (128 + SIGINT).
EXIT_INTERRUPTED = 130


class InputError(ValueError):
    """Invalid user input.

    Parameters
    ----------
    message : str
        What is wrong and what is allowed.
    source : str, optional
        File (or other origin, e.g. ``"--set"``, ``"command line"``) the value came from.
    key : str, optional
        Dotted key or field name of the value (``"simulation.dt"``, ``"--max-memory"``).
    value : object, optional
        The offending value.
    rule : str, optional
        Name of the rule broken (``"type"``, ``"range"``, ``"unknown-key"``,
        ``"memory-budget"``, ``"spectrum-band"`` ...; see :mod:`moorfat.inputs.validation`).

    Attributes
    ----------
    source, key, value, rule : as above
    reason : str
        ``message`` alone (without the source, key and value).
    """

    def __init__(self, message: str, *, source: str | None = None, key: str | None = None, value=None,
                 rule: str | None = None):
        self.source, self.key, self.value, self.reason, self.rule = source, key, value, message, rule
        where = ": ".join(p for p in (source, key) if p)
        shown = "" if value is None else f" = {_short(value)}"
        text = f"{where}{shown}: {message}" if where else message
        super().__init__(" ".join(text.split()))  # always one line

    def in_source(self, source: str | None) -> "InputError":
        """This error with ``source`` (the file) filled in when it names none.

        Constructors and model functions know the key of a bad value, not the file it came
        from; the reader that called them adds it.
        """
        if self.source or not source:
            return self
        err = InputError(self.reason, source=source, key=self.key, value=self.value, rule=self.rule)
        if hasattr(self, "problems"):
            err.problems = [Problem(p.message, p.key, p.value, p.rule, p.source or source) for p in self.problems]
        return err


def _short(value, limit: int = 200) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 5] + " ...)"


class SimulationError(InputError, RuntimeError):
    """The time integration failed (non-finite or runaway state); names the time and state.

    An :class:`InputError` (rule ``"integration"``): the record asked for cannot be
    followed with the given time step and device.
    """

    def __init__(self, message: str, *, source: str | None = None, key: str | None = "simulation.dt", value=None,
                 rule: str | None = "integration"):
        super().__init__(message, source=source, key=key, value=value, rule=rule)


@dataclass(frozen=True)
class Problem:
    """One thing wrong with an input, found by a check that raises nothing.

    Checks at every layer (the schema and the cross-field rules of
    :mod:`moorfat.inputs`, a BEM file held against its device in :mod:`moorfat.hydro.io`)
    return lists of problems, so a caller can report them all or raise the first
    (:func:`raise_problems`).

    Attributes
    ----------
    message : str
        What is wrong and what is allowed.
    key : str or None
        Dotted key (``"simulation.dt"``) or option (``"--out"``).
    value : object
        The offending value (``None`` when there is none, e.g. a missing key).
    rule : str
        Name of the rule (``"type"``, ``"range"``, ``"choice"``, ``"unknown-key"``,
        ``"missing"``, a cross-field rule of :mod:`moorfat.inputs.validation`,
        ``"memory-budget"``).
    source : str or None
        File or origin of the value.
    """

    message: str
    key: str | None = None
    value: Any = None
    rule: str = "schema"
    source: str | None = None

    def to_error(self) -> InputError:
        """This problem as the :class:`InputError` to raise."""
        return InputError(self.message, source=self.source, key=self.key, value=self.value, rule=self.rule)


def raise_problems(problems: Iterable[Problem]) -> None:
    """Raise the first problem as an :class:`InputError`; nothing if there is none.

    The error's ``problems`` attribute holds the whole list; its message says how many
    more there are.
    """
    problems = list(problems)
    if not problems:
        return
    first = problems[0]
    if len(problems) > 1:
        n = len(problems) - 1
        first = Problem(f"{first.message} ({n} more problem{'s' if n > 1 else ''} after this one)", first.key,
                        first.value, first.rule, first.source)
    err = first.to_error()
    err.problems = problems
    raise err


def suggest(name: str, candidates: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the closest candidate (difflib), else ``""``.

    The one "did you mean" of the package: unknown keys, sections, choices and swept keys
    all use it.
    """
    match = difflib.get_close_matches(str(name), [str(c) for c in candidates], n=1, cutoff=0.6)
    return f" (did you mean {match[0]!r}?)" if match else ""
