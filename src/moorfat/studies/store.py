"""The result store: an append-only journal of finished records, keyed by their inputs.

``DIR/records.jsonl`` holds one JSON line ``{"key": record_key, "row": {...}}`` per finished
record (the row: the run's keys and the record's :meth:`moorfat.sim.reducers.RecordResult.to_dict`;
rows of earlier versions, flat, are read by the same :meth:`~moorfat.sim.reducers.RecordResult.from_dict`), written, flushed and synced the moment the record is done, so a run killed at any
moment (SIGKILL included) loses only the records in flight. Reading keeps the rows of the
wanted keys that did not fail (the last line of a key wins); a line cut short by a crash
is skipped and the next append starts on a fresh line. Tables, NetCDF files and the
report are folded from this store, so every number has one origin.
"""

from __future__ import annotations

import json
import logging
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..output import plain_json

logger = logging.getLogger(__name__)

__all__ = ["JOURNAL", "ResultStore", "json_safe"]

#: File name of the journal in an output directory.
JOURNAL = "records.jsonl"


def json_safe(row: dict) -> dict:
    """A row with numpy scalars as Python numbers and NaN/inf as None, at any depth (plain JSON: the
    ``"null"`` rule of :func:`moorfat.output.plain_json`)."""
    return plain_json(row, nonfinite="null")


class ResultStore:
    """Append-only journal of finished records in a directory.

    Parameters
    ----------
    directory : path
        Output directory (created); the journal is ``directory / JOURNAL``.
    """

    def __init__(self, directory: str | os.PathLike) -> None:
        self.directory = Path(directory)
        self.path = self.directory / JOURNAL
        self._fh = None

    def read(self, wanted: Iterable[str] | None = None) -> dict[str, dict]:
        """Rows of the journal by key (only ``wanted`` keys when given; failed rows left out)."""
        wanted = None if wanted is None else set(wanted)
        done: dict[str, dict] = {}
        if not self.path.is_file():
            return done
        with self.path.open() as fh:
            for n, line in enumerate(fh, start=1):
                line = line.strip()
                if not line:
                    continue
                try:
                    item = json.loads(line)
                    key, row = item["key"], item["row"]
                except (ValueError, KeyError, TypeError):
                    logger.warning("%s: line %d is not a complete record (interrupted write?); ignored", self.path, n)
                    continue
                if (wanted is None or key in wanted) and not row.get("error"):
                    done[key] = row
        return done

    def _torn(self) -> bool:
        """Whether the journal's last line was cut short (no final newline); reads one byte."""
        if not self.path.is_file() or self.path.stat().st_size == 0:
            return False
        with self.path.open("rb") as fh:
            fh.seek(-1, os.SEEK_END)
            return fh.read(1) != b"\n"

    def __enter__(self) -> "ResultStore":
        self.directory.mkdir(parents=True, exist_ok=True)
        torn = self._torn()
        self._fh = self.path.open("a")
        if torn:  # a write cut by a crash: end that line so the next record starts clean
            self._fh.write("\n")
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def append(self, key: str, row: dict) -> None:
        """Journal one finished record now (flushed and synced); failed rows are not stored."""
        if self._fh is None:
            raise RuntimeError("ResultStore.append outside a 'with' block")
        if row.get("error"):
            return
        self._fh.write(json.dumps({"key": key, "row": json_safe(row)}) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())
