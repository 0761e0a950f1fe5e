"""The documentation's layout page lists the package as it is: every module of every
pipeline folder on it, nothing on it that is not in the tree (docs/guide/layout.md, the
layout the README points to), in the pipeline order the layering test checks."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "moorfat"
PAGE = ROOT / "docs" / "guide" / "layout.md"


def _page_modules() -> dict[str, list[str]]:
    """folder -> modules, read from the page's text block (``folder/  module  meaning`` lines
    and ``            module  meaning`` continuation lines, module names in column 12)."""
    block = PAGE.read_text().split("```text", 1)[1].split("```", 1)[0]
    out: dict[str, list[str]] = {}
    folder = None
    for line in block.splitlines():
        head = re.match(r"^([a-z_]+)/\s+([a-z_]+)\s", line)
        if head:
            folder = head.group(1)
            out.setdefault(folder, []).append(head.group(2))
        elif folder and re.match(r"^ {12}[a-z_]+\s", line):
            out[folder].append(line.split()[0])
    return out


def test_every_module_of_the_tree_is_on_the_layout_page_and_nothing_else():
    page = _page_modules()
    folders = sorted(p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()
                     and p.name not in ("examples",))
    assert sorted(page) == folders, (sorted(page), folders)
    for folder in folders:
        tree = sorted(p.stem for p in (PACKAGE / folder).glob("*.py") if p.stem not in ("__init__", "__main__"))
        if folder == "cli":  # "main: the command line; one module per verb beside it"
            assert page[folder] == ["main"]
            continue
        missing = sorted(set(tree) - set(page[folder]))
        extra = sorted(set(page[folder]) - set(tree))
        assert not missing and not extra, f"{folder}/: not on the page {missing}, not in the tree {extra}"


def test_the_page_lists_the_top_level_modules():
    block = PAGE.read_text().split("```text", 1)[1].split("```", 1)[0]
    first = block.strip().splitlines()[0]
    listed = {n.strip() for n in first.split("  ")[0].split(",")}
    tree = {p.stem for p in PACKAGE.glob("*.py")} - {"__init__"}
    assert listed == tree, (listed, tree)
