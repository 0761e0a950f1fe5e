"""Check the built site against the code: nothing public missing, every key with its unit and range.

Usage (from the repository root, after ``sphinx-build``)::

    python docs/check_site.py docs/_build/html

* API: every public function, class and constant of every module of the package
  (``docs/_ext/moorfat_api.py``: a module's ``__all__``, else its top-level names without a
  leading underscore; documented where it is defined) is in the site's ``objects.inv``
  with the role of its kind, and so has a page entry;
* configuration: every key of the schema (``docs/_ext/schema_adapter.py``, a loop over
  :mod:`moorfat.inputs.schema`) is a row of ``generated/configuration-keys.html`` in its
  section's table, with the schema's type, unit and range;
* command line: every sub-command of the argument parser has its section on
  ``reference/cli.html``.

Exit status 0 when all hold, 1 with every miss printed.
"""

from __future__ import annotations

import html
import re
import sys
import zlib
from html.parser import HTMLParser
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import moorfat_api  # noqa: E402
import schema_adapter  # noqa: E402

ROLES = {"function": {"py:function"}, "class": {"py:class"}, "exception": {"py:exception"},
         "data": {"py:data", "py:attribute"}}


def inventory(site: Path) -> dict[str, set[str]]:
    """``name -> {domain:role}`` of the site's ``objects.inv``."""
    raw = (site / "objects.inv").read_bytes()
    lines = raw.split(b"\n", 4)
    if not lines[0].startswith(b"# Sphinx inventory version 2"):
        raise SystemExit(f"check_site: {site / 'objects.inv'} is not a version 2 inventory")
    out: dict[str, set[str]] = {}
    for line in zlib.decompress(lines[4]).decode().splitlines():
        m = re.match(r"(.+?)\s+(\S+:\S+)\s+(-?\d+)\s+(\S+)\s+(.*)", line)
        if m:
            out.setdefault(m.group(1), set()).add(m.group(2))
    return out


def missing_api(site: Path) -> list[str]:
    inv = inventory(site)
    out = []
    for path, kind in sorted(moorfat_api.documented_objects().items()):
        if not inv.get(path, set()) & ROLES[kind]:
            out.append(f"API: {path} ({kind}) is not in the site's objects.inv")
    import importlib

    for module in moorfat_api.package_modules():
        if "py:module" not in inv.get(module, set()):
            out.append(f"API: module {module} has no page")
        if not (importlib.import_module(module).__doc__ or "").strip():
            out.append(f"API: module {module} has no docstring")
    return out


class _Tables(HTMLParser):
    """The rows (cell texts) of every table, with the id of the section holding it."""

    def __init__(self):
        super().__init__()
        self.tables: list[tuple[str, list[list[str]]]] = []
        self._section = ""
        self._row: list[str] | None = None
        self._cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section" and a.get("id"):
            self._section = a["id"]
        elif tag == "table":
            self.tables.append((self._section, []))
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None and self._row is not None:
            self._row.append(" ".join("".join(self._cell).split()))
            self._cell = None
        elif tag == "tr" and self._row is not None and self.tables:
            self.tables[-1][1].append(self._row)
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def _plain(text: str) -> str:
    """A schema text as the page shows it (markup of double backquotes removed)."""
    return " ".join(html.unescape(text.replace("``", "")).split())


def missing_keys(site: Path) -> list[str]:
    page = site / "generated" / "configuration-keys.html"
    parser = _Tables()
    parser.feed(page.read_text(encoding="utf-8"))
    tables = [rows for _, rows in parser.tables if rows and rows[0][:3] == ["key", "type", "unit"]]
    sections = list(schema_adapter.schema_sections().items())
    if len(tables) != len(sections):
        return [f"configuration: {len(tables)} key tables on the page, the schema has {len(sections)} sections"]
    out = []
    for ((file, section), keys), rows in zip(sections, tables):
        shown = {r[0].replace(" (required)", ""): r for r in rows[1:]}
        for k in keys:
            row = shown.get(k.key)
            where = f"{file} [{section}] {k.key}"
            if row is None:
                out.append(f"configuration: {where} is not on the page")
                continue
            if row[1] != k.kind:
                out.append(f"configuration: {where}: type {row[1]!r}, schema {k.kind!r}")
            if _plain(row[2]) != _plain(k.unit):
                out.append(f"configuration: {where}: unit {row[2]!r}, schema {k.unit!r}")
            if _plain(row[3]) != _plain(k.range):
                out.append(f"configuration: {where}: range {row[3]!r}, schema {k.range!r}")
            if (" (required)" in row[0]) != k.required:
                out.append(f"configuration: {where}: required {' (required)' in row[0]}, schema {k.required}")
    return out


def missing_commands(site: Path) -> list[str]:
    from moorfat.cli.main import build_parser

    text = (site / "reference" / "cli.html").read_text(encoding="utf-8")
    parser = build_parser()
    commands = [c for a in parser._actions if getattr(a, "choices", None) and isinstance(a.choices, dict)
                for c in a.choices]
    return [f"command line: moorfat {c} has no section on reference/cli.html" for c in commands
            if f"moorfat {c}" not in html.unescape(re.sub(r"<[^>]+>", "", text))]


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    site = Path(args[0])
    problems = missing_api(site) + missing_keys(site) + missing_commands(site)
    n_api = len(moorfat_api.documented_objects())
    n_keys = sum(len(v) for v in schema_adapter.schema_sections().values())
    for p in problems:
        print(p, file=sys.stderr)
    print(f"check_site: {n_api} public objects, {n_keys} configuration keys: "
          f"{'all documented' if not problems else f'{len(problems)} problem(s)'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
