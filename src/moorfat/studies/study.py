"""The study object: expand, run, fold, post-process, write.

::

    from moorfat.studies import Study

    study = Study.from_toml("case-study-1.toml")
    result = study.run(out="cs1", executor="local")
    result.configurations      # pandas: one row per configuration (AEP, efficiency, damage, life, ...)
    result.steps               # pandas: the control steps 0-2 of a damping sweep (or None)
    result.cases               # pandas: one row per record
    result.dataset             # xarray over (configuration, sea_state, tide, seed): the fold

:meth:`Study.run` only orchestrates: :func:`moorfat.studies.sweep.site_cases` per
configuration, one :func:`moorfat.studies.runner.run_records` call for all records (the
result store makes it resumable and extendable), one fold of every record
(:func:`moorfat.studies.fold.fold_records`) and its exposure table
(:func:`moorfat.studies.exposure.exposure_table`), then the post-processors of that fold
for all configurations at once (:func:`moorfat.studies.postprocess.site_numbers`, the same
numbers as ``moorfat site-fatigue`` gives a configuration; the linear frequency-domain
screening for the first configuration only, the cross-check of the rainflow result the
report shows), the tables (:mod:`moorfat.studies.tables`), the control steps and the Pareto front
(:mod:`.tradeoffs`), the extreme loads (:mod:`.loads`) and ``study.json`` (:mod:`.meta`).
"""

from __future__ import annotations

import contextlib
import logging
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from .spec import StudySpec, load_study
from .tables import OPTIONAL_TABLES, RECORD_COLUMNS, write_study  # noqa: F401 - their home before

logger = logging.getLogger(__name__)

__all__ = ["Study", "StudyResult"]


@dataclass
class StudyResult:
    """Tables of a finished study (the files of the output directory).

    Attributes
    ----------
    configurations : pandas.DataFrame
        One row per configuration (integer ``configuration``).
    cases : pandas.DataFrame
        One row per record.
    tides, annual, damage_by_sea_state : pandas.DataFrame
        Per configuration x tide case, x component, x sea state x component.
    optimal_damping : pandas.DataFrame or None
        The damping chosen per sea state and tide by steps 1 and 2.
    dataset : xarray.Dataset
        The fold (:func:`moorfat.studies.fold.fold_records`): every record's numbers over
        (configuration, sea_state, tide, seed) and ``component``, units in the attributes,
        with each cell's ``mpm_N`` when extremes are assessed (``study.nc``).
    meta : dict
        The content of ``study.json`` (of a reused fold: with this call's counts and times).
    damage : xarray.Dataset
        The annual damage of every cell (:attr:`moorfat.studies.postprocess.SiteNumbers.damage`:
        ``damage_per_year`` over configuration, sea_state, tide, component, ...).
    steps : pandas.DataFrame or None
        The control steps 0-2 of a damping sweep
        (:func:`moorfat.studies.tradeoffs.control_steps`), ``steps.csv``; ``None`` when the
        damping is not swept.
    """

    configurations: pd.DataFrame
    cases: pd.DataFrame
    tides: pd.DataFrame
    annual: pd.DataFrame
    damage_by_sea_state: pd.DataFrame
    optimal_damping: pd.DataFrame | None
    dataset: Any
    meta: dict
    damage: Any
    steps: pd.DataFrame | None = None
    extremes: pd.DataFrame | None = None
    return_tension: pd.DataFrame | None = None
    uls: pd.DataFrame | None = None
    #: True when the run computed nothing and the stored fold of the unchanged study was
    #: returned (:mod:`moorfat.studies.cache`): tables, evidence and report were kept.
    reused: bool = False


class Study:
    """A design study: a validated study file plus its site.

    Parameters
    ----------
    spec : StudySpec
        From :func:`moorfat.studies.spec.load_study`.
    """

    def __init__(self, spec: StudySpec) -> None:
        from ..waves.scatter import load_scatter_table

        self.spec = spec
        self._expanded = None
        self.table = load_scatter_table(spec.site)
        self.cells = self.table.cells(min_percent=spec.min_probability)
        if not self.cells:
            raise InputError("no sea state above the threshold", source=spec.source, key="study.min_probability",
                             value=spec.min_probability)
        from .spec import MAX_RECORDS

        n_tides = 1 if spec.tide == "none" else len(self.table.tide or [0]) if spec.tide == "table" else len(spec.tide)
        n_records = len(spec.configurations) * len(self.cells) * len(spec.seeds) * (n_tides + spec.mean_level_reference)
        if n_records > MAX_RECORDS:
            raise InputError(f"the study has about {n_records:.3g} records, more than {MAX_RECORDS:.3g}; reduce the sweep, "
                             "the seeds or the sea states", source=spec.source, key="study", value=n_records)
        # each configuration was validated once, when the study file was read
        self.records_by_configuration = list(spec.records)

    @classmethod
    def from_toml(cls, path: str | Path, overrides: list[str] | None = None) -> "Study":
        """Study of a TOML file (``--set`` overrides: ``study.*``, ``sweep.SECTION.KEY`` or the base configuration)."""
        return cls(load_study(path, overrides))

    # ------------------------------------------------------------------ pieces
    @property
    def tides(self):
        """The tide cases (``None`` = the table's)."""
        tide = self.spec.tide
        if tide == "none":
            return [(0.0, 1.0)]
        if tide == "table":
            return None
        return list(tide)

    def expand(self):
        """Records and case table of every configuration.

        Returns
        -------
        records : list of RecordSpec
        cases : pandas.DataFrame
            :func:`moorfat.studies.sweep.site_cases` columns plus ``configuration`` and the
            swept keys.
        parts : list of (RecordSpec, list of RecordSpec, pandas.DataFrame)
            Per configuration: its base spec, records and cases.
        """
        if self._expanded is not None:
            records, cases, parts = self._expanded
            return list(records), cases.copy(), list(parts)
        from .sweep import site_cases

        parts = []
        records: list = []
        frames = []
        for c, (conf, rs) in enumerate(zip(self.spec.configurations, self.records_by_configuration)):
            recs, cases = site_cases(rs, self.table, cells=self.cells, tides=self.tides, seeds=self.spec.seeds,
                                     tp_method=self.spec.tp_method,
                                     mean_level_reference=self.spec.mean_level_reference)
            recs = [_relabel(r, f"c{c:03d}-{r.label}") for r in recs]
            cases = cases.copy()
            cases.insert(0, "configuration", c)
            for j, key in enumerate(self.spec.swept_keys):
                cases.insert(1 + j, key, [conf.get(key)] * len(cases))
            cases["label"] = [r.label for r in recs]
            parts.append((rs, recs, cases))
            records.extend(recs)
            frames.append(cases)
        # a study is a pure function of its spec: expanded once (the CLI checks the
        # records before the run, the run uses them)
        self._expanded = (records, pd.concat(frames, ignore_index=True), parts)
        return self.expand()

    # ------------------------------------------------------------------ run
    def run(self, out: str | Path | None = None, *, executor: str | Any = "local", n_workers: int | None = None,
            scheduler: str | None = None, progress: bool = False, report: bool = False,
            evidence: bool | None = None, store: str | Path | None = None) -> StudyResult:
        """Run the study (resumable with ``out``) and fold its tables.

        With ``out`` the directory is locked for the run (:mod:`.lock`), and a rerun that
        computes no record of an unchanged study returns its stored fold (:mod:`.cache`).

        Parameters
        ----------
        out : path, optional
            Output directory: the result store and every table (see the user guide, "Design studies").
        executor : str or Executor
            ``"local"`` (process pool), ``"dask"`` (``LocalCluster`` of ``n_workers``, or
            ``scheduler``), or an executor object.
        n_workers : int, optional
            Workers (default all cores).
        scheduler : str, optional
            Address of a running dask scheduler.
        progress : bool
            Progress bar on a terminal.
        report : bool
            Also write ``report.html`` and ``report.pdf`` (needs ``out``).
        evidence : bool, optional
            Write the report's evidence (:mod:`moorfat.studies.evidence`: verification,
            the governing records' ranges, the snatch excerpt); default with ``report``.
        store : path, optional
            Directory of the result store when it is not ``out`` (the trials of an
            optimisation share one, :mod:`moorfat.studies.optimise`); only with
            ``out=None`` (nothing else is written then).

        Returns
        -------
        StudyResult
        """
        from .executors import OnDemand, executor_for
        from .runner import run_records

        t0 = time.perf_counter()
        evidence = report if evidence is None else evidence
        if store is not None and out is not None:
            raise ValueError("give out or store, not both")  # a caller's bug: the store of a study is its out
        with contextlib.ExitStack() as stack:
            if out is not None:
                from .cache import code_fingerprint
                from .lock import directory_lock

                # the code this run loaded, hashed now (kept for the process): the fold's stamp,
                # written at the end, must not vouch for files edited while the run was going
                code_fingerprint()
                stack.enter_context(directory_lock(out))
                reused = self.stored(out, report=report, evidence=evidence)  # an unchanged finished study
                if reused is not None:
                    return reused
            records, cases, _ = self.expand()
            phases = {"expand": time.perf_counter() - t0}
            # one executor (one dask cluster) for the records and the contour's, started if a record needs it
            ex = stack.enter_context(OnDemand(executor_for(executor, n_workers=n_workers, scheduler=scheduler))
                                     if isinstance(executor, str) else OnDemand(executor, borrowed=True))
            run = run_records(records, out=out if store is None else store, executor=ex, progress=progress)
            phases["records"] = run.wall_seconds
            result = self._fold(run, cases, records, ex, out=out, progress=progress, evidence=evidence, t0=t0,
                                store=store, phases=phases)
            if out is not None:
                _bring_report(out, report)
            return result

    def stored(self, out: str | Path, *, report: bool, evidence: bool) -> StudyResult | None:
        """The stored fold of this unchanged, finished study in ``out`` (:func:`moorfat.studies.cache.reuse_fold`:
        its deleted or edited outputs written again), its report brought up to date; ``None``
        when there is none for the current inputs. Call it holding the directory's lock."""
        from .cache import reuse_fold

        result = reuse_fold(self, out, evidence=evidence)
        if result is not None:
            _bring_report(out, report)
        return result

    def _fold(self, run, cases, records, ex, *, out, progress, evidence, t0, store=None,
              phases: dict | None = None) -> StudyResult:
        """The tables of a run (and the contour's records on the same executor ``ex``); ``phases``
        collects the wall time of each stage [s] (``study.json`` ``phase_seconds``)."""
        from .exposure import exposure_table
        from .fold import fold_records
        from .loads import study_loads
        from .meta import study_meta
        from .postprocess import _spectral_damage, site_numbers
        from .tables import cases_table, configuration_table, damage_by_sea_state
        from .tradeoffs import control_steps

        spec, specs = self.spec, self.records_by_configuration
        phases, tic = {} if phases is None else phases, time.perf_counter()
        results = run.results()
        ds = fold_records(cases, results, components=[comp.name for comp, _ in specs[0].fatigue],
                          swept_keys=spec.swept_keys)
        exposure = exposure_table(ds)
        from ..fatigue.damage import resolve_dff

        numbers = site_numbers(ds, exposure, specs, dff=1.0 if spec.dff is None else resolve_dff(spec.dff))
        # the linear frequency-domain screening of the first configuration: the rainflow's cross-check
        first = (cases["configuration"] == 0).to_numpy()
        fd = _spectral_damage(specs[0], [r for r, keep in zip(records, first) if keep],
                              cases[first].drop(columns=["configuration", *spec.swept_keys]).reset_index(drop=True),
                              exposure=exposure)
        annual = numbers.annual.copy()
        for column, total in (("damage_per_year_dirlik", "total_dirlik"),
                              ("damage_per_year_narrow_band", "total_narrow_band")):
            annual[column] = np.nan
            annual.loc[annual["configuration"] == 0, column] = fd[total].values
        frame = cases_table(cases, ds, run)
        configurations = configuration_table(ds, exposure, numbers, specs, spec, self.table.period_type)
        steps, optimal = control_steps(configurations, frame, spec, numbers, exposure)
        _mark_pareto(configurations, steps)
        phases["fold"], tic = time.perf_counter() - tic, time.perf_counter()
        loads = study_loads(self, frame, [None if r is None else r.peaks for r in results], configurations, ds,
                            exposure, executor=ex, out=out if store is None else store, progress=progress,
                            records=records)
        configurations, frame = loads.pop("configurations"), loads.pop("cases")
        phases["extremes"], tic = time.perf_counter() - tic, time.perf_counter()
        # the smallest catalogue line that passes, per configuration and control step (studies/sizing.py);
        # a compliant line re-simulated with its size until the size holds ([sizing] resimulate)
        configurations, steps, sizing_meta = self._size(configurations, steps, loads.get("uls"), ex,
                                                        store=out if store is None else store)
        phases["sizing"] = time.perf_counter() - tic
        if "mpm_N" in frame:  # each cell's MPM on its records (study.nc)
            ds["mpm_N"] = (ds["probability"].dims, np.full(ds["probability"].shape, np.nan), {"units": "N"})
            from .fold import record_index

            ds["mpm_N"].values[record_index(frame)[0]] = frame["mpm_N"].to_numpy(dtype=float)
        meta = study_meta(self, run, numbers, ds, configurations, steps, time.perf_counter() - t0)
        meta["uls"] = loads.pop("uls_meta")
        meta["sizing"] = sizing_meta
        meta["phase_seconds"] = dict(phases)  # expand, records, fold, extremes (contour records included), sizing
        complete = not loads.pop("n_failed_contour") and not meta["n_failed"]  # (a rerun retries failed records)
        meta["extremes"] = spec.extremes
        result = StudyResult(configurations=configurations, cases=frame, tides=numbers.tides, annual=annual,
                             damage_by_sea_state=damage_by_sea_state(numbers, ds, exposure), optimal_damping=optimal,
                             dataset=ds, meta=meta, damage=numbers.damage, steps=steps, **loads)
        if out is not None:
            from .cache import fold_key, save_fold
            from .evidence import discard_evidence, write_evidence

            tables = write_study(result, out, self.table)
            proofs = write_evidence(self, result, records, out) if evidence else discard_evidence(out)
            if complete:
                save_fold(out, fold_key(self, out), result, tables, proofs)
        return result

    def _size(self, configurations: pd.DataFrame, steps: pd.DataFrame | None, uls: pd.DataFrame | None, ex, *,
              store) -> tuple[pd.DataFrame, pd.DataFrame | None, dict]:
        """The sizing columns of the configurations and the control steps (:mod:`.sizing`).

        A compliant line is re-simulated (``[sizing] resimulate``, default true) through this
        study's runner, executor and result store (:meth:`run` with ``store``): the study of
        the configurations to re-run, each with its sized line (:func:`.spec.with_lines`).
        A control step 0 is its configuration (the same sizing); steps 1 and 2 iterate on the
        study of their group's configurations with the step's size (:func:`_size_steps`).
        """
        from .sizing import SIZING_COLUMNS, size_configurations
        from .spec import with_lines

        spec, specs = self.spec, self.records_by_configuration
        options = spec.sizing or {"resimulate": True, "max_iterations": 5}
        counts = {"resimulate": bool(options["resimulate"]), "max_iterations": int(options["max_iterations"]),
                  "n_resimulations": 0, "n_computed": 0, "n_reused": 0, "iterations": {}}

        def resimulate(lines: dict):
            sub = with_lines(spec, lines)
            order = list(lines)
            result = Study(sub).run(out=None, store=store, executor=ex)
            counts["n_resimulations"] += 1
            counts["n_computed"] += int(result.meta["n_computed"])
            counts["n_reused"] += int(result.meta["n_reused"])
            conf = result.configurations.copy()
            conf["configuration"] = [order[int(c)] for c in conf["configuration"]]
            rows = None if result.uls is None else result.uls.copy()
            if rows is not None and len(rows):
                rows["configuration"] = [order[int(c)] if isinstance(c, (int, np.integer)) else c
                                         for c in rows["configuration"]]
            return conf, rows, {c: sub.records[j] for j, c in enumerate(order)}

        configurations = size_configurations(configurations, uls, spec, specs,
                                             resimulate=resimulate if options["resimulate"] else None,
                                             max_iterations=int(options["max_iterations"]),
                                             trace=counts["iterations"])
        counts["iterations"] = {str(c): runs for c, runs in counts["iterations"].items()}
        def resimulate_group(todo: dict):
            # one study per distinct line: the configurations of the steps' groups, each with that line
            rows, records = [], {}
            by_line: dict = {}
            for i, (step, group, line) in todo.items():
                by_line.setdefault((line.diameter, line.grade), (line, {}))[1][i] = (step, group)
            for line, wanted in by_line.values():
                confs = sorted({c for _, group in wanted.values() for c in group})
                sub = with_lines(spec, dict.fromkeys(confs, line))
                result = Study(sub).run(out=None, store=store, executor=ex)
                counts["n_resimulations"] += 1
                counts["n_computed"] += int(result.meta["n_computed"])
                counts["n_reused"] += int(result.meta["n_reused"])
                for i, (step, group) in wanted.items():
                    chosen = result.steps[result.steps["step"] == step]
                    for k in [k for k in spec.swept_keys if k in chosen.columns and k != "device.pto_damping"]:
                        chosen = chosen[chosen[k] == steps[k].iloc[i]]
                    row = chosen.iloc[0].copy()
                    row["configuration"] = i
                    rows.append(row)
                    records[i] = sub.records[confs.index(group[0])]
            return pd.DataFrame(rows), None, records

        if steps is not None and len(steps):
            steps = _size_steps(steps, configurations, spec, specs, SIZING_COLUMNS,
                                resimulate_group if options["resimulate"] else None)
        return configurations, steps, counts


# ====================================================================== helpers
def _size_steps(steps: pd.DataFrame, configurations: pd.DataFrame, spec, specs, columns, resimulate_group
                ) -> pd.DataFrame:
    """The sizing columns of the control steps.

    Step 0 is the configuration it chose: its sizing. Steps 1 and 2 choose the damping per sea
    state among their group's configurations; they are sized from their own damage
    (``annual_damage.<component>``, fatigue only: a step has no design tension) on their
    group's record and, for a compliant line with ``resimulate_group``, by the same iteration
    as a configuration: every configuration of the group re-run with the step's size, the
    step chosen again from them (:func:`moorfat.studies.tradeoffs.control_steps`).
    """
    from .sizing import size_configurations
    from .tradeoffs import DAMPING_KEY

    others = [k for k in spec.swept_keys if k != DAMPING_KEY]

    def group_of(row) -> list[int]:
        match = np.ones(len(configurations), dtype=bool)
        for k in others:
            match &= (configurations[k] == row[k]).to_numpy()
        return [int(c) for c in configurations["configuration"][match]]

    rows = steps.reset_index(drop=True)
    keyed = rows.assign(configuration=list(range(len(rows))))

    def resimulate(lines: dict):
        return resimulate_group({i: (str(rows["step"].iloc[i]), group_of(rows.iloc[i]), line)
                                 for i, line in lines.items()})

    step0 = (rows["step"] == "step0").to_numpy()
    sized = size_configurations(keyed[~step0], None, spec, specs, record_of=lambda row: specs[group_of(row)[0]],
                                resimulate=resimulate if resimulate_group is not None else None,
                                max_iterations=int((spec.sizing or {}).get("max_iterations", 5)))
    by_conf = configurations.set_index("configuration")
    values = {k: [] for k in columns}
    later = iter(sized.to_dict("records"))
    for i in range(len(rows)):
        row = by_conf.loc[int(rows["configuration"].iloc[i])] if step0[i] else next(later)
        for k in columns:
            values[k].append(row[k])
    out = steps.copy()
    for k in columns:
        out[k] = values[k]
    return out


def _bring_report(out: str | Path, report: bool) -> None:
    """The report of ``out`` brought up to date (rebuilt only if its inputs changed), or removed:
    never a report of other tables."""
    from ..report.build import discard_report, write_report

    if report:
        write_report(out)
    else:
        discard_report(out)


def _relabel(spec, label: str):
    from dataclasses import replace

    return replace(spec, label=label)


def _mark_pareto(configurations: pd.DataFrame, steps: pd.DataFrame | None) -> None:
    """The ``pareto`` column of both tables: the configurations and the control steps are judged
    together (no other design, configuration or step, has less damage and more energy)."""
    from .tradeoffs import pareto_front

    designs = [configurations] if steps is None else [configurations, steps]
    front = pareto_front(np.concatenate([d["annual_damage"].to_numpy(dtype=float) for d in designs]),
                         np.concatenate([d["aep_MWh"].to_numpy(dtype=float) for d in designs]))
    configurations["pareto"] = front[:len(configurations)]
    if steps is not None:
        steps["pareto"] = front[len(configurations):]
