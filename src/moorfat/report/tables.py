"""Rows of the study's files -> the report context's tables (plain data, SI units).

A table is ``{"columns": [...], "rows": [...]}``: a column is ``{"key", "label", "unit",
"scale", "kind"}`` (``scale`` multiplies the SI value for display in ``unit``; ``kind`` is
``"num"``, ``"int"``, ``"text"``, ``"bool"`` or ``"pass"``), a row maps column keys to
values (``None`` for a missing number). Values are copied from the files, never computed.
"""

from __future__ import annotations

from typing import Any

from ..output import plain_json

__all__ = ["DEVICE_FIELDS", "column", "table_of", "plain", "as_bool", "as_number", "key_label", "key_columns",
           "configuration_label", "device_rows", "scatter_grid", "need_columns"]

#: Device fields: label, display unit, scale from SI (None: not a number).
DEVICE_FIELDS: dict[str, tuple[str, str, float | None]] = {
    "immersion": ("immersion (nominal), centre below the surface", "m", 1.0),
    "equilibrium_immersion": ("immersion at equilibrium", "m", 1.0),
    "water_depth": ("water depth", "m", 1.0),
    "tether_length": ("tether length at rest", "m", 1.0),
    "pretension": ("pretension", "kN", 1e-3),
    "mass": ("floater mass (given)", "t", 1e-3),
    "rigid_mass": ("floater mass", "t", 1e-3),
    "spring_stiffness": ("power-unit spring stiffness", "kN/m", 1e-3),
    "pto_damping": ("PTO damping", "kN s/m", 1e-3),
    "pto_exponent": ("PTO damping exponent", "-", 1.0),
    "power_unit_height": ("power-unit height", "m", 1.0),
    "fairlead_offset": ("fairlead below the floater centre", "m", 1.0),
    "tether_model": ("tether model", "", None),
    "tether_stiffness": ("tether axial stiffness EA", "MN", 1e-6),
    "hydrostatics": ("hydrostatics", "", None),
    "end_stop_law": ("end-stop law", "", None),
    "stroke_total": ("stroke between the stops", "m", 1.0),
    "stroke_up": ("free stroke up", "m", 1.0),
    "stroke_down": ("free stroke down", "m", 1.0),
    "end_stop_height": ("end-stop height", "m", 1.0),
    "stator_height": ("stator height", "m", 1.0),
    "end_stop_damping": ("end-stop damping", "kN s/m", 1e-3),
    "contact_stiffness": ("stop contact stiffness", "kN/m", 1e-3),
    "contact_damping_ratio": ("stop contact damping ratio", "-", 1.0),
    "loss_factor": ("loss factor (effective / absorbed)", "-", 1.0),
    "rated_power": ("rated power", "kW", 1e-3),
    "control": ("control", "", None),
    "latch_threshold": ("latching threshold", "m", 1.0),
    "lock_model": ("lock model", "", None),
    "lock_damping": ("lock damping", "kN s/m", 1e-3),
    "slow_drift": ("slow drift", "", None),
    "drift_coefficients": ("drift coefficients", "", None),
    "rho": ("water density", "kg/m³", 1.0),
    "g": ("gravity", "m/s²", 1.0),
}
_FLOATER_FIELDS = {"radius": ("floater radius", "m"), "height": ("floater height", "m"),
                   "chamfer_length": ("chamfer length", "m"), "displaced_volume": ("displaced volume", "m³"),
                   "waterplane_area": ("waterplane area", "m²"), "draft": ("draft", "m")}


# ============================================================================ small helpers
def plain(value: Any) -> Any:
    """A numpy / pandas scalar as plain Python; NaN and NA become None, infinities stay (the
    ``"missing"`` rule of :func:`moorfat.output.plain_json`)."""
    return plain_json(value, nonfinite="missing")


def as_bool(value: Any) -> bool | None:
    """A file's boolean (``True``, ``"False"``, 1, ...) as bool; None when missing or not one."""
    value = plain(value)
    if value is None or isinstance(value, bool):
        return value
    if isinstance(value, str):
        low = value.strip().lower()
        if low in ("true", "1", "yes"):
            return True
        if low in ("false", "0", "no"):
            return False
        return None
    return bool(value)


def as_number(value: Any) -> float | None:
    """A file's number as float; None when missing, NaN or not a number."""
    value = plain(value)
    if value is None or isinstance(value, bool):
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def need_columns(frame, path, columns: tuple[str, ...]) -> None:
    """Raise an :class:`moorfat.errors.InputError` naming the file if ``frame`` lacks one of ``columns``."""
    from ..errors import InputError

    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise InputError(f"missing columns {missing} (study output contract)", source=str(path), key="columns")


def column(key: str, label: str, unit: str = "", *, scale: float = 1.0, kind: str = "num") -> dict[str, Any]:
    """One table column of the context (see the module docstring)."""
    return {"key": key, "label": label, "unit": unit, "scale": scale, "kind": kind}


def table_of(columns: list[dict], frame) -> dict[str, Any]:
    """The rows of a DataFrame as a context table of ``columns`` (values copied, by kind)."""
    rows = []
    for _, r in frame.iterrows():
        row = {}
        for c in columns:
            v = r.get(c["key"]) if c["key"] in r.index else None
            if c["kind"] in ("bool", "pass"):
                row[c["key"]] = as_bool(v)
            elif c["kind"] == "text":
                v = plain(v)
                row[c["key"]] = None if v is None else str(v)
            elif c["kind"] == "int":
                v = as_number(v)
                row[c["key"]] = None if v is None else int(v)
            else:
                row[c["key"]] = as_number(v)
        rows.append(row)
    return {"columns": columns, "rows": rows}



#: Shorter labels of device fields as swept keys (table headers, configuration names).
_KEY_LABELS = {"immersion": "immersion", "equilibrium_immersion": "immersion at equilibrium",
               "stroke_total": "stroke between stops", "spring_stiffness": "spring stiffness",
               "loss_factor": "loss factor"}


def key_label(key: str) -> tuple[str, str, float]:
    """Label, display unit and scale of a swept key (``device.pto_damping`` -> PTO damping, kN s/m)."""
    section, _, name = key.partition(".")
    if section == "device" and name in DEVICE_FIELDS:
        label, unit, scale = DEVICE_FIELDS[name]
        return _KEY_LABELS.get(name, label), unit, 1.0 if scale is None else scale
    return key, "", 1.0


def key_columns(keys: list[str], frame) -> list[dict]:
    """Columns of the swept keys (numeric when the file's values are numbers)."""
    cols = []
    for k in keys:
        label, unit, scale = key_label(k)
        numeric = k in frame and as_number(frame[k].dropna().iloc[0] if frame[k].notna().any() else None) is not None
        cols.append(column(k, label, unit, scale=scale, kind="num" if numeric else "text"))
    return cols


def configuration_label(row: dict, keys: list[str]) -> str:
    """``"PTO damping = 300 kN s/m, stroke between the stops = 4 m"`` for a configuration row."""
    parts = []
    for k in keys:
        label, unit, scale = key_label(k)
        v = row.get(k)
        n = as_number(v)
        text = f"{n * scale:.4g}" if n is not None else ("–" if v is None else str(v))
        parts.append(f"{label} = {text}{(' ' + unit) if unit and unit != '-' and n is not None else ''}")
    return ", ".join(parts)


def device_rows(device: dict) -> list[dict[str, Any]]:
    """The device table: ``{"label", "value", "unit", "scale"}`` per field of ``Device.to_dict()``."""
    rows = []
    floater = device.get("floater")
    if isinstance(floater, dict):
        rows.append({"label": "floater", "value": floater.get("kind"), "unit": "", "scale": None})
        for k, (label, unit) in _FLOATER_FIELDS.items():
            v = as_number(floater.get(k))
            if v:  # zero height / chamfer: not that shape's parameter
                rows.append({"label": label, "value": v, "unit": unit, "scale": 1.0})
    elif floater is not None:
        rows.append({"label": "floater", "value": str(floater), "unit": "", "scale": None})
    for k, (label, unit, scale) in DEVICE_FIELDS.items():
        if k not in device:
            continue
        v = plain(device[k])
        if v is None and k not in ("rated_power",):
            continue
        if k == "rated_power" and v is None:  # inf in the device, null in JSON
            rows.append({"label": label, "value": "none", "unit": "", "scale": None})
            continue
        if isinstance(v, bool):
            rows.append({"label": label, "value": "yes" if v else "no", "unit": "", "scale": None})
        elif scale is None or isinstance(v, str):
            rows.append({"label": label, "value": str(v), "unit": "", "scale": None})
        else:
            rows.append({"label": label, "value": as_number(v), "unit": unit, "scale": scale})
    known = set(DEVICE_FIELDS) | {"floater", "name", "description"}
    for k, v in device.items():
        if k not in known and plain(v) is not None and not isinstance(v, (dict, list)):
            n = as_number(v)
            rows.append({"label": k, "value": n if n is not None else str(v), "unit": "",
                         "scale": 1.0 if n is not None else None})
    return rows


def scatter_grid(scatter, frame, value: str) -> list[list[float | None]]:
    """Column ``value`` of rows (``hm0``, ``period``) laid on the scatter table's bins.

    Returns a nested list of shape (n_period, n_height), None where no row falls.
    """
    import numpy as np

    grid: list[list[float | None]] = [[None] * len(scatter.heights) for _ in scatter.periods]
    for _, r in frame.iterrows():
        i = np.flatnonzero(np.isclose(scatter.periods, float(r["period"]), rtol=1e-9, atol=1e-9))
        j = np.flatnonzero(np.isclose(scatter.heights, float(r["hm0"]), rtol=1e-9, atol=1e-9))
        if i.size and j.size:
            grid[int(i[0])][int(j[0])] = as_number(r[value])
    return grid


