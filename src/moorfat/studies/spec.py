"""Study files (TOML): what a design study sweeps, over which site, against which criteria.

A study file has a ``[study]`` table, the base configuration (``base = "FILE.toml"``
relative to the study file, and/or inline ``[device]``, ``[hydrodynamics]``, ``[waves]``,
``[simulation]``, ``[fatigue]`` tables, which override the base file's keys), and either a
``[sweep]`` (full factorial) or a list of ``[[configurations]]``::

    [study]
    name = "case-study-1"
    base = "sphere-irregular.toml"
    site = "douro"                  # bundled name or a CSV path (relative to the study file)
    min_probability = 0.5           # [%] cells below are not simulated
    tp_method = "moments-clipped"   # Te -> Tp: moments-clipped (default), moments, ratio
    n_seeds = 1                     # or seeds = [1, 2, 3]
    tide = "none"                   # "table", "none" or [{level = -0.8, fraction = 0.5}, ...]
    mean_level_reference = false    # add the mean level as a reference tide case
    design_life_years = 20.0
    dff = 1.0                       # number or a key of sn_curves/design_fatigue_factors.toml
    peak_threshold_N = 1.0e6        # count peaks of T - F_p above it

    [sweep]
    "device.immersion" = [0.0, 3.75, 7.5]
    "device.pto_damping" = { base = 2.5e5, multipliers = [0.5, 1.0, 1.5] }
    "device.control" = ["none", "latching"]

Every problem is one :class:`moorfat.errors.InputError` naming the file, the dotted key,
the value and the rule (unknown keys with a "did you mean").
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InputError, raise_problems, suggest
from ..inputs.schema import MAX_SEEDS, TP_METHODS, study_fields  # noqa: F401 (re-exported)

__all__ = ["StudySpec", "load_study", "parse_study", "apply_config", "configuration_records", "with_lines"]

_NUMBER = (int, float)
RUN_SECTIONS = ("device", "environment", "hydrodynamics", "waves", "simulation", "fatigue")
OTHER_SECTIONS = ("study", "sweep", "configurations", "uls", "extremes", "optimise", "sizing")
#: Bounds that keep a study file from asking for more records than any machine holds.
MAX_CONFIGURATIONS = 100_000
MAX_RECORDS = 10_000_000


def __getattr__(name: str) -> Any:
    # the [study] keys under their old name (one release): the schema's fields
    if name == "STUDY_KEYS":
        return study_fields()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@dataclass(frozen=True)
class StudySpec:
    """A validated study file.

    Attributes
    ----------
    source : str
        The study file.
    name, description : str
    base : dict
        The base run configuration (plain TOML data, inline tables merged over the base file).
    base_source : str
        File the base came from (for relative paths inside it).
    site : str
        Scatter table (bundled name or resolved path).
    min_probability : float or None
        Cell threshold [%].
    tp_method : str
    seeds : tuple of int
    tide : str or tuple of dict
        ``"table"``, ``"none"`` or explicit cases.
    mean_level_reference : bool
    design_life_years : float or None
    dff : float or str
    peak_threshold : float or None
        [N].
    configurations : tuple of dict
        One ``{dotted key: value}`` per configuration (expanded sweep or explicit list).
    swept_keys : tuple of str
        The keys that vary between configurations, in file order.
    uls : dict or None
        The ``[uls]`` table (partial factors and their source), validated.
    extremes : dict or None
        The ``[extremes]`` table with its defaults.
    uls_factors : moorfat.extremes.uls.UlsFactors or None
        The partial factors of ``[uls]`` (resolved once, with their source).
    records : tuple of moorfat.sim.record.RecordSpec
        Each configuration's validated record at the mean level (the study's thresholds
        in its assessment): validated once, here, and expanded over the site by the study.
    optimise : dict or None
        The ``[optimise]`` table with its defaults (``moorfat optimise``), validated;
        ``moorfat study`` ignores it.
    sizing : dict
        The ``[sizing]`` table with its defaults (:func:`moorfat.inputs.schema.sizing_fields`):
        ``resimulate`` (default true: a compliant line is sized by re-simulating it with
        each size, :func:`moorfat.studies.sizing.iterate_compliant`) and ``max_iterations``.
    """

    source: str
    name: str
    description: str
    base: dict
    base_source: str
    site: str
    min_probability: float | None
    tp_method: str
    seeds: tuple
    tide: Any
    mean_level_reference: bool
    design_life_years: float | None
    dff: Any
    peak_threshold: float | None
    configurations: tuple
    swept_keys: tuple
    uls: dict | None = None
    extremes: dict | None = None
    uls_factors: Any = None
    records: tuple = ()
    optimise: dict | None = None
    sizing: dict | None = None


def load_study(path: str | Path, overrides: list[str] | None = None) -> StudySpec:
    """Read and validate a study file; ``overrides`` are ``section.key=value`` strings (``--set``).

    ``--set`` applies to the ``[study]`` table (``study.n_seeds=2``), to a key of the
    ``[optimise]`` table (``optimise.n_trials=12``), to the ``[sizing]`` table
    (``sizing.resimulate=false``), to the values of a swept key of the ``[sweep]`` table
    (``sweep.device.pto_damping=[4e5, 1.8e6]``, the swept key itself dotted) or to the
    base configuration (``simulation.duration=600``).
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("study file not found", source=str(path))
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML ({exc})", source=str(path)) from exc
    except UnicodeDecodeError as exc:
        raise InputError("not a text file", source=str(path)) from exc
    return parse_study(data, source=str(path), overrides=overrides or [])


def parse_study(data: Mapping[str, Any], *, source: str = "<study>", overrides: list[str] | None = None) -> StudySpec:
    """Validate study data (the parsed TOML); see the module docstring for the keys.

    The tables are held against :mod:`moorfat.inputs.schema` (``[study]``, ``[extremes]``,
    ``[uls]``, the swept keys), the ``[study]`` rules are
    :func:`moorfat.inputs.validation.check_study_table`'s, and every configuration is
    validated once as a run configuration (its record kept in :attr:`StudySpec.records`).
    """
    from ..inputs.config import apply_overrides, parse_override, validate
    from ..inputs.schema import check_table, with_defaults
    from ..inputs.validation import check_study_table

    data = copy.deepcopy(dict(data))
    sections = RUN_SECTIONS + OTHER_SECTIONS
    for section in data:
        if section not in sections:
            raise InputError(f"unknown key{suggest(section, sections)}; allowed: {', '.join(sections)}", source=source,
                             key=section, rule="unknown-key")
    study = data.get("study")
    if not isinstance(study, dict):
        raise InputError("missing [study] table", source=source, key="study", rule="missing")
    run_overrides, sweep_overrides = [], set()
    for text in overrides or []:
        key, value = parse_override(text)
        if key.startswith("study."):
            study[key[len("study."):]] = value
        elif key.startswith("sweep."):
            _override_sweep(data, key[len("sweep."):], value, source=source)
            sweep_overrides.add(key[len("sweep."):])
        elif key.startswith("optimise."):
            _override_optimise(data, key[len("optimise."):], value, source=source)
        elif key.startswith("sizing."):  # checked with the table (inputs.schema.sizing_fields)
            if not isinstance(data.setdefault("sizing", {}), dict):
                raise InputError("must be a table", source=source, key="sizing", rule="type")
            data["sizing"][key[len("sizing."):]] = value
        else:
            run_overrides.append(text)
    raise_problems(check_study_table(study, source=source))
    study = with_defaults(study, study_fields())
    here = Path(source).parent if source not in ("<study>", "") else Path(".")
    # ---- base configuration
    base: dict[str, Any] = {}
    base_source = source
    if study.get("base") is not None:
        base_path = Path(study["base"])
        if not base_path.is_absolute():
            base_path = here / base_path
        if not base_path.is_file():
            raise InputError("base configuration file not found", source=source, key="study.base",
                             value=study["base"], rule="file")
        try:
            base = tomllib.loads(base_path.read_text())
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"not valid TOML ({exc})", source=str(base_path), rule="syntax") from exc
        base_source = str(base_path)
    for section in RUN_SECTIONS:
        if section in data:
            if not isinstance(data[section], dict):
                raise InputError("must be a table", source=source, key=section, rule="type")
            base.setdefault(section, {}).update(data[section])
    if not base:
        raise InputError("give a base configuration: study.base or inline [device], [waves], [simulation] tables",
                         source=source, key="study.base", rule="missing")
    base = apply_overrides(base, run_overrides, source=source)
    base_cfg = validate(base, source=base_source)  # the base itself must be a valid configuration
    if not base_cfg.fatigue:
        raise InputError("a study needs fatigue components: add [[fatigue.components]] to the base configuration",
                         source=source, key="fatigue", rule="missing")
    if base_cfg.waves.kind != "irregular":
        raise InputError("a study needs irregular waves in the base configuration (their spectrum is used)",
                         source=source, key="waves.kind", value=base_cfg.waves.kind, rule="choice")
    # ---- site, seeds, tide
    site = study["site"]
    if not site.lower().endswith(".csv") and "/" not in site:
        site_ref = site
    else:
        p = Path(site)
        site_ref = str(p if p.is_absolute() else here / p)
    if study.get("seeds") is not None:
        seeds = tuple(int(x) for x in study["seeds"])
    else:
        seeds = tuple(range(1, study["n_seeds"] + 1))
    tide = study["tide"]
    if not isinstance(tide, str):
        tide = tuple(dict(c) for c in tide)
    # ---- configurations
    if "sweep" in data and "configurations" in data:
        raise InputError("give [sweep] or [[configurations]], not both", source=source, key="sweep", rule="exclusive")
    configurations: list[dict] = [{}]
    swept: list[str] = []
    if "sweep" in data:
        from .sweep import expand_sweep

        sweep = {}
        if not isinstance(data["sweep"], dict):
            raise InputError("must be a table of dotted keys to lists of values", source=source, key="sweep",
                             rule="type")
        n_conf = 1
        for key, value in data["sweep"].items():
            _check_dotted(key, source=source, where="sweep.")
            sweep[key] = _sweep_values(key, value, source="--set" if key in sweep_overrides else source)
            swept.append(key)
            n_conf *= len(sweep[key])
        if n_conf > MAX_CONFIGURATIONS:
            raise InputError(f"the sweep has {n_conf} configurations, more than {MAX_CONFIGURATIONS}", source=source,
                             key="sweep", value=n_conf, rule="range")
        configurations = expand_sweep(sweep)
    elif "configurations" in data:
        items = data["configurations"]
        if not isinstance(items, list) or not items or not all(isinstance(c, dict) for c in items):
            raise InputError("must be a list of [[configurations]] tables", source=source, key="configurations",
                             rule="type")
        configurations = []
        for i, c in enumerate(items):
            flat = _flatten(c)
            for key in flat:
                _check_dotted(key, source=source, where=f"configurations[{i}].")
                if key not in swept:
                    swept.append(key)
            configurations.append(flat)
    # ---- extremes and ULS
    extremes = None
    if "extremes" in data:
        from ..inputs.schema import extremes_fields

        raise_problems(check_table(data["extremes"], extremes_fields(), prefix="extremes", source=source))
        extremes = with_defaults(data["extremes"], extremes_fields())
        extremes["return_periods"] = sorted({float(v) for v in extremes["return_periods"]}
                                            | {float(extremes["design_return_period"])})
    uls = uls_factors = None
    if "uls" in data:
        from ..extremes.uls import uls_factors_from_config
        from ..inputs.schema import uls_fields

        if extremes is None:
            raise InputError("a ULS check needs the extreme loads: add an [extremes] table", source=source,
                             key="uls", rule="missing")
        raise_problems(check_table(data["uls"], uls_fields(), prefix="uls", source=source))
        uls = dict(data["uls"])
        uls_factors = uls_factors_from_config(uls, source=source)  # validated now, used by the run
    # hook (issue 23): the optimiser's table, validated by the input layer (moorfat.studies.optimise runs it)
    optimise = None
    if "optimise" in data:
        from ..inputs.schema import optimise_fields
        from ..inputs.validation import check_optimise_table

        raise_problems(check_optimise_table(data["optimise"], source=source))
        optimise = with_defaults(data["optimise"], optimise_fields())
    from ..inputs.schema import sizing_fields

    sizing = data.get("sizing", {})
    raise_problems(check_table(sizing, sizing_fields(), prefix="sizing", source=source))
    sizing = with_defaults(sizing, sizing_fields())
    # every configuration is a valid run configuration: validated once, now, before any run
    thr = study.get("peak_threshold_N")
    low = None if extremes is None else extremes["low_tension_threshold_N"]
    records = configuration_records(base, configurations, base_source=base_source, source=source,
                                    base_cfg=base_cfg, peak_threshold=thr, extremes=extremes is not None,
                                    low_tension_threshold=low)
    min_p, life = study.get("min_probability"), study.get("design_life_years")
    return StudySpec(
        source=source, name=str(study.get("name") or Path(source).stem),
        description=str(study.get("description") or ""), base=base, base_source=base_source, site=site_ref,
        min_probability=None if min_p is None else float(min_p), tp_method=study["tp_method"], seeds=seeds, tide=tide,
        mean_level_reference=bool(study["mean_level_reference"]),
        design_life_years=None if life is None else float(life), dff=study["dff"],
        peak_threshold=None if thr is None else float(thr), configurations=tuple(configurations),
        swept_keys=tuple(swept), uls=uls, extremes=extremes, uls_factors=uls_factors, records=tuple(records),
        optimise=optimise, sizing=sizing,
    )


def _override_optimise(data: dict, name: str, value: Any, *, source: str) -> None:
    """``--set optimise.KEY=VALUE``: one scalar key of the ``[optimise]`` table (``n_trials``,
    ``seed``, ``objective``, ...); the table's checks run on the result as on the file."""
    table = data.get("optimise")
    if not isinstance(table, dict):
        raise InputError("the study file has no [optimise] table to override", source="--set",
                         key=f"optimise.{name}", value=value, rule="missing")
    if "." in name or isinstance(table.get(name), dict) or name in ("variables", "constraints"):
        raise InputError("only the [optimise] table's own keys can be set (n_trials, seed, objective, warm_start, "
                         "parallel_trials); edit variables and constraints in the file", source="--set",
                         key=f"optimise.{name}", value=value, rule="unknown-key")
    table[name] = value


def configuration_records(base: Mapping[str, Any], configurations, *, base_source: str, source: str,
                          base_cfg=None, peak_threshold: float | None, extremes: bool,
                          low_tension_threshold: float | None) -> list:
    """Each configuration's validated record at the mean level, with the study's assessment.

    Parameters
    ----------
    base : mapping
        The base run configuration (plain TOML data).
    configurations : sequence of dict
        ``{dotted key: value}`` per configuration.
    base_source, source : str
        The base's file and the study file (messages).
    base_cfg : moorfat.inputs.config.RunConfig, optional
        The validated base (used for an empty configuration).
    peak_threshold, low_tension_threshold : float or None
        [N].
    extremes : bool
        Whether the records keep their peaks for the extreme loads.

    Returns
    -------
    list of moorfat.sim.record.RecordSpec
    """
    from ..inputs.config import validate

    records = []
    for i, conf in enumerate(configurations):
        try:
            cfg = validate(apply_config(base, conf), source=base_source) if conf or base_cfg is None else base_cfg
        except InputError as exc:
            where = ", ".join(f"{k} = {v!r}" for k, v in conf.items()) or "base"
            raise InputError(f"configuration {i} ({where}): {exc}", source=source, key=exc.key,
                             value=exc.value, rule=exc.rule) from None
        records.append(cfg.spec.with_assessment(
            peak_threshold=None if peak_threshold is None else float(peak_threshold), extremes=extremes,
            low_tension_threshold=low_tension_threshold))
    return records


def with_lines(spec: StudySpec, lines: Mapping[int, Any]) -> StudySpec:
    """The study of the configurations ``lines`` names, each with its tether replaced by a line.

    The sizing's re-simulation (:func:`moorfat.studies.sizing.iterate_compliant`): configuration
    ``c`` of ``spec`` with ``device.tether_diameter`` and ``device.tether_grade`` of
    ``lines[c]`` (a :class:`moorfat.lines.materials.LineType` of the tether's material), its
    records validated as the study file's are. The new study's configuration ``j`` is the
    ``j``-th key of ``lines``; it does not iterate itself (``[sizing] resimulate = false``).
    """
    from dataclasses import replace

    configurations = []
    for c, line in lines.items():
        conf = dict(spec.configurations[c])
        conf["device.tether_diameter"] = float(line.diameter)
        if line.grade is not None:
            conf["device.tether_grade"] = line.grade
        configurations.append(conf)
    low = None if spec.extremes is None else spec.extremes["low_tension_threshold_N"]
    records = configuration_records(spec.base, configurations, base_source=spec.base_source, source=spec.source,
                                    peak_threshold=spec.peak_threshold, extremes=spec.extremes is not None,
                                    low_tension_threshold=low)
    return replace(spec, configurations=tuple(configurations), records=tuple(records),
                   sizing={**(spec.sizing or {}), "resimulate": False})


def _override_sweep(data: dict, key: str, value: Any, *, source: str) -> None:
    """``--set sweep.SECTION.KEY=VALUES``: replace the values of one entry of the study's ``[sweep]``.

    Only a key the file sweeps can be overridden (its values are then checked as the
    file's are, :func:`_sweep_values`); anything else is an :class:`InputError` naming
    the swept keys, with a "did you mean".
    """
    sweep = data.get("sweep")
    if not isinstance(sweep, dict) or not sweep:
        raise InputError(f"the study file has no [sweep] table ({source}); override a swept key of a study that "
                         "sweeps, or the base configuration with section.key=value", source="--set",
                         key=f"sweep.{key}", value=value, rule="unknown-key")
    if key not in sweep:
        allowed = [f"sweep.{k}" for k in sweep]
        raise InputError(f"not a swept key of the study{suggest(f'sweep.{key}', allowed)}; allowed: "
                         f"{', '.join(allowed)}", source="--set", key=f"sweep.{key}", value=value,
                         rule="unknown-key")
    sweep[key] = value


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"device": {"immersion": 1}}`` or ``{"device.immersion": 1}`` -> ``{"device.immersion": 1}``."""
    out: dict[str, Any] = {}
    for k, v in table.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and "." not in k and not prefix:
            out.update(_flatten(v, prefix=f"{key}."))
        else:
            out[key] = v
    return out


def _check_dotted(key: str, *, source: str, where: str) -> None:
    from ..inputs.schema import check_dotted_key

    problem = check_dotted_key(key, source=source, where=where)
    if problem is not None:
        raise problem.to_error()


def _sweep_values(key: str, value: Any, *, source: str) -> list:
    """A sweep entry: a non-empty list, or ``{base, multipliers}`` for a scaled list."""
    if isinstance(value, dict):
        if set(value) != {"base", "multipliers"}:
            raise InputError("a scaled sweep is { base = X, multipliers = [...] }", source=source,
                             key=f"sweep.{key}", value=value)
        base, mult = value["base"], value["multipliers"]
        if not isinstance(base, _NUMBER) or isinstance(base, bool) or not isinstance(mult, list) or not mult \
                or not all(isinstance(m, _NUMBER) and not isinstance(m, bool) for m in mult):
            raise InputError("base must be a number and multipliers a non-empty list of numbers", source=source,
                             key=f"sweep.{key}", value=value)
        return [float(base) * float(m) for m in mult]
    if not isinstance(value, list) or not value:
        raise InputError("must be a non-empty list of values", source=source, key=f"sweep.{key}", value=value)
    if len({repr(v) for v in value}) != len(value):
        raise InputError("values must be distinct", source=source, key=f"sweep.{key}", value=value)
    return list(value)


def apply_config(base: Mapping[str, Any], configuration: Mapping[str, Any]) -> dict:
    """The base configuration data with one configuration's dotted keys set (a copy).

    An old key name sets the value where the base holds it
    (:func:`moorfat.inputs.config.set_value`).
    """
    from ..inputs.config import set_value

    out = copy.deepcopy(dict(base))
    for key, value in configuration.items():
        set_value(out, key, value)
    return out
