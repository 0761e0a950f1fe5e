"""The documentation's generated pages cover the code (without building the site).

The site build (``sphinx-build -W``, ``docs/check_site.py`` in CI) checks the rendered
pages; these check the generators they are made from: every key of the one schema is a
row of the configuration reference, every public name of every module is documented, and
every error rule the code raises has a line on the troubleshooting page.
"""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

EXT = Path(__file__).resolve().parents[1] / "docs" / "_ext"
if not EXT.is_dir():  # pragma: no cover - an installed package without its docs
    pytest.skip("docs/_ext is not in this checkout", allow_module_level=True)
pytest.importorskip("numpydoc")  # the docs extra (.ci/run runs this file after installing it)
sys.path.insert(0, str(EXT))

import moorfat_api  # noqa: E402
import schema_adapter  # noqa: E402


def test_every_schema_key_is_a_row_of_the_configuration_reference():
    from moorfat.inputs import schema

    tables = {("run", s): t for s, t in schema.run_schema().items()}
    tables[("run", "fatigue.components")] = schema.component_fields()
    tables[("study", "study")] = schema.study_fields()
    tables[("study", "extremes")] = schema.extremes_fields()
    tables[("study", "uls")] = schema.uls_fields()
    tables[("study", "sizing")] = schema.sizing_fields()
    rows = schema_adapter.schema_sections()
    for where, fields in tables.items():
        shown = {k.key: k for k in rows[where]}
        assert set(shown) == set(fields), where
        for name, field in fields.items():
            k = shown[name]
            assert k.kind == field.kind and k.required == field.required, (where, name)
            if field.low is not None or field.high is not None:
                assert field.range_text() in k.range, (where, name, k.range)
            if field.choices:
                assert all(f"``{c}``" in k.range for c in field.choices), (where, name, k.range)
            if "[" in (field.allowed or "") and field.kind == "number":
                assert k.unit and f"[{k.unit}]" in field.allowed, (where, name, k.unit)


def test_every_public_name_is_documented_where_it_is_defined():
    documented = moorfat_api.documented_objects()
    for modname in moorfat_api.package_modules():
        module = importlib.import_module(modname)
        for name in moorfat_api.public_names(modname):
            path = moorfat_api.definition(modname, name)
            assert path in documented, f"{modname}.{name} (defined as {path}) is on no API page"
            assert moorfat_api._lookup(path) is getattr(module, name)


def test_every_error_rule_raised_has_a_description_or_a_message():
    import moorfat_pages

    found = moorfat_pages.rules_in_code()
    described = moorfat_pages.rules_described()
    for rule in ("range", "unknown-key", "dt-waves", "tether-length", "statics"):
        assert rule in found, rule
    assert not [r for r, e in found.items() if not (described.get(r) or e["messages"])]
    # every rule validation's docstring describes is one the code raises
    assert not set(described) - set(found), set(described) - set(found)
