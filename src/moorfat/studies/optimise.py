"""Constrained design optimisation over a study: ``moorfat optimise STUDY.toml --out DIR``.

A study file's ``[optimise]`` table (schema :func:`moorfat.inputs.schema.optimise_fields`,
rules :func:`moorfat.inputs.validation.check_optimise_table`) names the variables (dotted
keys of the run configuration: continuous ranges, integers, choices), the objective(s) and
the constraints::

    [optimise]
    objective = "aep"            # or "aep_per_line_mass", "line_mass", or a list: a Pareto front
    n_trials = 40
    seed = 1

    [optimise.variables]
    "device.immersion" = { low = 0.0, high = 7.5, step = 7.5 }
    "device.pto_damping" = { low = 1.0e5, high = 4.0e5 }
    "device.control" = { choices = ["none", "latching"] }

    [optimise.constraints]
    fatigue_life_years = { min = 20.0 }
    uls_utilisation = { max = 1.0 }

Every trial is one configuration of the study (the study's ``[sweep]`` or
``[[configurations]]`` replaced by the trial's values) run by the one runner
(:meth:`moorfat.studies.Study.run`) against one result store, ``DIR/records.jsonl``: a
record two trials share is computed once. The sampler is optuna's (TPE with constraints for
one objective, NSGA-II for several), seeded; its trials live in ``DIR/optuna.db`` (SQLite),
so an optimisation killed at any moment continues from its stored trials (a trial cut short
is run again: its records are in the store) and a finished one runs no trial and no record.
The budget ``n_trials`` counts distinct designs: a design the sampler proposes again (on a
discrete space) is neither evaluated nor counted; it is a failed trial for the sampler (no
second weight on one point) and the nearest untried design is queued instead. The first
trials are the best designs of a frequency-domain screening (:mod:`.screening`), then its
best design once its bias is corrected by those trials; TPE (multivariate, its random start
scaled with the budget) continues. ``parallel_trials`` trials are asked together (the
constant liar) and run as one study, their records on the executor together.

Outputs in DIR: ``trials.csv`` (one row per trial: parameters, objective(s), the constrained
columns, ``feasible``, the sized line, records computed / reused, the record keys it used),
``best.json`` (the best feasible design, or the least-violating trial when none is feasible,
with the constraint missed and by how much) and the study tables of the best design (the
same files as ``moorfat study``, its records taken from the store) and, with ``report``, its
report with the "Design answer" section.
"""

from __future__ import annotations

import copy
import hashlib
import json
import logging
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from .screening import design_key
from .tradeoffs import pareto_mask  # noqa: F401  (re-exported: the Pareto mask of several objectives lives there)

logger = logging.getLogger(__name__)

__all__ = ["OPTUNA_DB", "TRIALS", "BEST", "Variable", "OptimisationResult", "variables_of", "trial_data",
           "objective_values", "constraint_values", "optimise"]

#: Files of an optimisation directory.
OPTUNA_DB = "optuna.db"
TRIALS = "trials.csv"
BEST = "best.json"
SCREENING = "screening.csv"
#: The constraint value of a trial whose constrained column is undefined (NaN) [-]: violated.
UNDEFINED_VIOLATION = 1.0e3


@dataclass(frozen=True)
class Variable:
    """One design variable of ``[optimise.variables]``.

    Attributes
    ----------
    key : str
        Dotted run-configuration key (``"device.pto_damping"``).
    kind : {"float", "integer", "choice"}
    low, high : float or None
        Bounds (in the key's unit).
    step : float or None
        Grid step (discrete values ``low, low + step, ...``).
    log : bool
        Log-scale sampling.
    choices : tuple or None
        The allowed values of a choice variable.
    """

    key: str
    kind: str
    low: float | None = None
    high: float | None = None
    step: float | None = None
    log: bool = False
    choices: tuple | None = None

    def suggest(self, trial) -> Any:
        """The value of this variable for an optuna trial."""
        if self.kind == "choice":
            return trial.suggest_categorical(self.key, list(self.choices))
        if self.kind == "integer":
            return trial.suggest_int(self.key, int(self.low), int(self.high), step=int(self.step or 1), log=self.log)
        return trial.suggest_float(self.key, float(self.low), float(self.high), step=self.step, log=self.log)


@dataclass
class OptimisationResult:
    """What :func:`optimise` found.

    Attributes
    ----------
    trials : pandas.DataFrame
        ``trials.csv``.
    best : dict
        ``best.json``.
    n_evaluated : int
        Trials evaluated by this call (0: the optimisation was finished before).
    study : moorfat.studies.StudyResult or None
        The study of the best design (its tables in DIR).
    """

    trials: pd.DataFrame
    best: dict
    n_evaluated: int
    study: Any = None


def variables_of(table: dict) -> list[Variable]:
    """The validated ``[optimise.variables]`` as :class:`Variable` objects, in file order."""
    out = []
    for key, spec in table["variables"].items():
        if "choices" in spec:
            out.append(Variable(key=key, kind="choice", choices=tuple(spec["choices"])))
        else:
            out.append(Variable(key=key, kind=spec.get("type", "float"), low=spec["low"], high=spec["high"],
                                step=spec.get("step"), log=bool(spec.get("log", False))))
    return out


def _objectives(table: dict) -> list[str]:
    objective = table.get("objective", "aep")
    return [objective] if isinstance(objective, str) else list(objective)


def trial_data(data: dict, params: dict | list[dict]) -> dict:
    """The study data of one trial (or of a batch of trials run together): the file's data with
    one configuration per trial, ``params``."""
    out = copy.deepcopy(dict(data))
    for section in ("sweep", "configurations", "optimise"):
        out.pop(section, None)
    out["configurations"] = [dict(p) for p in ([params] if isinstance(params, dict) else params)]
    return out


def objective_values(row: dict, names: list[str]) -> list[float]:
    """The objective values of a trial's configuration row (NaN where undefined).

    ``aep`` = ``aep_MWh`` [MWh/year]; ``aep_per_line_mass`` = ``aep_MWh / line_mass_kg``
    [MWh/year/kg] of the sized line; ``line_mass`` = ``line_mass_kg`` [kg].
    """
    from ..inputs.schema import OPTIMISE_OBJECTIVES

    out = []
    for name in names:
        column = OPTIMISE_OBJECTIVES[name][0]
        if "/" in column:
            a, b = (c.strip() for c in column.split("/"))
            num, den = _number(row.get(a)), _number(row.get(b))
            out.append(num / den if den > 0 else math.nan)
        else:
            out.append(_number(row.get(column)))
    return out


def constraint_values(row: dict, constraints: dict) -> list[float]:
    """optuna's constraint values of a trial (``<= 0`` is satisfied), relative to each bound.

    ``{min = b}``: ``(b - v) / |b|``; ``{max = b}``: ``(v - b) / |b|`` (``|b| = 0``: the
    difference itself); an undefined column (NaN) counts as :data:`UNDEFINED_VIOLATION`.
    """
    out = []
    for column, bound in constraints.items():
        (side, b), = bound.items()
        v = _number(row.get(column))
        if math.isnan(v):
            out.append(UNDEFINED_VIOLATION)
            continue
        scale = abs(float(b)) or 1.0
        out.append(((float(b) - v) if side == "min" else (v - float(b))) / scale)
    return out


def _number(value) -> float:
    if value is None or isinstance(value, (bool, np.bool_, str)):
        return math.nan
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _problem_key(data: dict, overrides: list[str], spec) -> str:
    """SHA-256 of what the trials are a function of: the study data, the overrides, the base
    (not the budget: a larger ``n_trials`` continues the same optimisation)."""
    data = copy.deepcopy(dict(data))
    (data.get("optimise") or {}).pop("n_trials", None)
    text = json.dumps({"data": data, "overrides": list(overrides), "base": spec.base}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


#: configuration columns copied into ``trials.csv`` (besides the constrained ones)
ROW_COLUMNS = ("aep_MWh", "fatigue_life_years", "uls_utilisation", "peaks_over_threshold_per_year", "tide_loss",
               "required_diameter_m", "required_grade", "line_mass_kg", "sized_fatigue_life_years",
               "sized_uls_utilisation", "sizing_note")


def _evaluate(data: dict, batch: list[dict], *, source: str, overrides: list[str], store: Path, executor,
              compiled: dict | None = None) -> list[dict]:
    """Run a batch of trials' configurations through the study runner as one study (their
    records on the executor together); each trial's configuration row and records.

    A record two trials of the batch share (or one already in the store) is computed once;
    ``n_computed`` counts a record computed now for the first trial of the batch using it.
    ``compiled``: with ``{"pending": True}``, the first record to compute is first run once in
    this process and discarded (:func:`_compile_here`), then ``pending`` is False.
    """
    from ..sim.record import record_key
    from .spec import parse_study
    from .store import ResultStore
    from .study import Study

    study = Study(parse_study(trial_data(data, batch), source=source, overrides=overrides))
    records, cases, _ = study.expand()
    keys = [record_key(r) for r in records]
    stored = set(ResultStore(store).read(set(keys)))
    todo = [r for r, k in zip(records, keys) if k not in stored]
    if todo and compiled is not None and compiled.get("pending"):
        compiled["pending"] = False
        _compile_here(todo[0])
    result = study.run(out=None, store=store, executor=executor)
    conf = result.configurations
    conf = conf[conf["configuration"].map(lambda c: isinstance(c, (int, np.integer)))].set_index("configuration")
    rows, seen = [], set(stored)
    by_conf = cases["configuration"].to_numpy()
    for i in range(len(batch)):
        mine = sorted({k for k, c in zip(keys, by_conf) if c == i})
        row = conf.loc[i].to_dict()
        row["n_computed"] = sum(k not in seen for k in mine)
        row["n_reused"] = len(mine) - row["n_computed"]
        seen.update(mine)
        row["records"] = ";".join(sorted(set(result.cases.loc[result.cases["configuration"] == i, "key"].astype(str))))
        rows.append(row)
    return rows


def _compile_here(record) -> None:
    """Run one record in this process and discard it: the worker pools the trials start (fork)
    then inherit its compiled kernels instead of each worker loading them again (measured on
    the demo's trials: 3.2-3.6 s per trial against 6.5-7.7 s). Nothing of it is kept, so no
    number changes; a failure is only logged (the runner reports the record's own)."""
    from .pool import hydro_for_spec, record_row

    try:
        record_row(0, record, hydro_for_spec(record))
    except Exception:  # noqa: BLE001 - a speed-up only
        logger.debug("compiling in the parent failed", exc_info=True)


def warm_start_count(table: dict, names: list[str]) -> int:
    """Trials started from the frequency-domain screening (``[optimise] warm_start``; default a
    tenth of the budget, at least 1, at most 10: the screening's next best designs are its
    neighbours, and its bias-corrected best follows them; 0 for several objectives or another
    objective than ``aep``, which the screening does not predict)."""
    if table.get("warm_start") is not None:
        return int(table["warm_start"])
    if names != ["aep"]:
        return 0
    return max(1, min(10, int(table["n_trials"]) // 10))


def startup_count(table: dict, n_warm: int) -> int:
    """TPE's start before its model (``[optimise] n_startup_trials``): by default the warm start
    plus a tenth of the budget (at least 2 trials, at most 10: optuna's default of 10 would spend
    a 12-trial budget on its start)."""
    if table.get("n_startup_trials") is not None:
        return int(table["n_startup_trials"])
    return max(2, n_warm + min(10, int(table["n_trials"]) // 10))


def _corrected_start(study, out: Path, constraints: dict, n_warm: int, tried, finite: bool) -> None:
    """Once the warm start's trials are evaluated: queue the best untried design of the screening
    scaled to the time domain at them (:func:`moorfat.studies.screening.corrected`), once."""
    import optuna

    keys = study.user_attrs.get("warm_start_keys")
    if not keys or study.user_attrs.get("corrected_start") is not None or not (out / SCREENING).is_file():
        return
    done = [t for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
            if "duplicate_of" not in t.user_attrs]
    if len(done) < n_warm:
        return
    from .screening import corrected, warm_start

    screening = pd.read_csv(out / SCREENING, keep_default_na=False, na_values=[""]).fillna({"error": ""})
    scaled = corrected(screening, keys, [(t.params, t.user_attrs) for t in done])
    seen = {design_key({k: p[k] for k in keys if k in p}) for p in
            (t.params for t in study.get_trials(deepcopy=False))}
    pick = None
    if scaled is not None:
        pick = next((p for p in warm_start(scaled, keys, constraints, len(scaled)) if design_key(p) not in seen), None)
    study.set_user_attr("corrected_start", pick or {})
    if pick is not None:
        study.enqueue_trial(pick, skip_if_exists=False)
        logger.info("the screening scaled to the time domain at %d trials: its best untried design next", len(done))


def _tell(study, trial, row: dict, names: list[str], directions: list[str], constraints: dict) -> None:
    """Tell optuna a finished trial: its objective(s), constraints and ``trials.csv`` columns."""
    values = objective_values(row, names)
    cons = constraint_values(row, constraints)
    undefined = [n for n, v in zip(names, values) if math.isnan(v)]
    for k in {*ROW_COLUMNS, *constraints, "n_computed", "n_reused", "records"}:
        if k in row:
            trial.set_user_attr(k, _plain_attr(row[k]))
    trial.set_user_attr("feasible", bool(all(c <= 0 for c in cons)) and not undefined)
    if undefined:  # e.g. AEP per line mass where no catalogue line passes: infeasible, worst value
        trial.set_user_attr("objective_undefined", ", ".join(undefined))
        # the sampler needs a number: the worst of its direction (trials.csv keeps NaN)
        values = [(0.0 if d == "maximize" else 1.0e30) if math.isnan(v) else v for v, d in zip(values, directions)]
        cons = [max(c, UNDEFINED_VIOLATION) for c in cons] + [UNDEFINED_VIOLATION]
    trial.set_user_attr("constraints", cons)
    for name, c in zip([*constraints, "objective_defined"], cons):
        trial.set_constraint(name, c)
    study.tell(trial, values if len(values) > 1 else values[0])


def _plain_attr(value):
    if isinstance(value, (np.floating, float)):
        return None if not math.isfinite(float(value)) else float(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.bool_,)):
        return bool(value)
    return value


def optimise(path: str | Path, out: str | Path, *, overrides: list[str] | None = None, executor: str | Any = "local",
             n_workers: int | None = None, scheduler: str | None = None, report: bool = False,
             on_trial=None) -> OptimisationResult:
    """Run (or continue) the optimisation of a study file's ``[optimise]`` table.

    Parameters
    ----------
    path : path
        Study file with an ``[optimise]`` table.
    out : path
        Optimisation directory (result store, ``optuna.db``, ``trials.csv``, ``best.json``,
        the best design's tables).
    overrides : list of str, optional
        ``--set`` overrides, applied to every trial (``study.*`` or the base configuration).
    executor, n_workers, scheduler
        As for :meth:`moorfat.studies.Study.run` (one executor for all trials).
    report : bool
        Write the best design's report (with the "Design answer" section).
    on_trial : callable, optional
        Called with each finished trial's ``trials.csv`` row (the CLI prints it).

    Returns
    -------
    OptimisationResult

    Raises
    ------
    moorfat.errors.InputError
        No ``[optimise]`` table, a bad one (the input layer's message), or a directory
        holding an optimisation of another problem.
    """
    try:
        import optuna
    except ImportError:
        raise InputError("moorfat optimise needs optuna: pip install 'moorfat[optimise]'", key="optimise",
                         rule="missing") from None

    from .executors import OnDemand, executor_for
    from .lock import directory_lock
    from .spec import parse_study
    from .study import Study

    path, out = Path(path), Path(out)
    overrides = list(overrides or [])
    if not path.is_file():
        raise InputError("study file not found", source=str(path))
    try:
        data = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"not valid TOML ({exc})", source=str(path)) from exc
    spec = parse_study(data, source=str(path), overrides=overrides)  # the whole file, [optimise] included
    if spec.optimise is None:
        raise InputError("no [optimise] table: give variables, an objective and a trial budget (README "
                         "'Design optimisation')", source=str(path), key="optimise", rule="missing")
    table = spec.optimise
    variables = variables_of(table)
    names = _objectives(table)
    constraints = dict(table.get("constraints") or {})
    from ..inputs.schema import OPTIMISE_OBJECTIVES

    directions = [OPTIMISE_OBJECTIVES[n][1] for n in names]
    problem = _problem_key(data, overrides, spec)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    out.mkdir(parents=True, exist_ok=True)
    with directory_lock(out):
        storage = optuna.storages.RDBStorage(f"sqlite:///{(out / OPTUNA_DB).resolve()}")
        # constraints reach the samplers through Trial.set_constraint (optuna 5: constrained TPE, NSGA-II)
        seed, budget = int(table.get("seed", 1)), int(table["n_trials"])
        n_warm = warm_start_count(table, names)
        if len(names) > 1:
            sampler = optuna.samplers.NSGAIISampler(seed=seed)
        else:  # multivariate TPE (the variables' joint density), its random start scaled with the budget
            sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=startup_count(table, n_warm),
                                                 multivariate=True, constant_liar=True)
        study = optuna.create_study(study_name=spec.name, storage=storage, sampler=sampler, directions=directions,
                                    load_if_exists=True)
        stored = study.user_attrs.get("problem")
        if stored is None:
            study.set_user_attr("problem", problem)
        elif stored != problem:
            raise InputError("the directory holds an optimisation of another study file, [optimise] table or --set: "
                             "use a new --out directory", source=str(out / OPTUNA_DB), key="--out")
        # trials cut short by a kill: failed, and their designs queued again (their records are stored)
        for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
            storage.set_trial_user_attr(t._trial_id, "interrupted", True)
            storage.set_trial_state_values(t._trial_id, optuna.trial.TrialState.FAIL)
            study.enqueue_trial(t.params, skip_if_exists=False)
            logger.info("trial %d was interrupted: run again", t.number)
        from .screening import finite_space

        space = finite_space(variables)  # every design of a finite space (None: a continuous one)
        if n_warm and not study.user_attrs.get("warm_start") and not study.get_trials(deepcopy=False):
            # the physically informed start: the best designs of the linear frequency-domain screening first
            from .screening import candidate_designs, screen_designs, warm_start

            designs, _ = candidate_designs(variables)
            screening = screen_designs(designs, lambda p: Study(parse_study(trial_data(data, p), source=str(path),
                                                                             overrides=overrides)))
            from ..output import atomic_write

            atomic_write(out / SCREENING, lambda tmp: screening.to_csv(tmp, index=False))
            for p in warm_start(screening, list(designs[0]) if designs else [], constraints, n_warm):
                study.enqueue_trial(p, skip_if_exists=False)
            study.set_user_attr("warm_start", len(screening))
            study.set_user_attr("warm_start_keys", list(designs[0]) if designs else [])
            logger.info("screened %d designs in the frequency domain; the best %d are the first trials",
                        len(screening), n_warm)

        def counted() -> int:
            return sum(1 for t in study.get_trials(deepcopy=False)
                       if (t.state == optuna.trial.TrialState.COMPLETE and "duplicate_of" not in t.user_attrs)
                       or (t.state == optuna.trial.TrialState.FAIL and "error" in t.user_attrs))

        pending: set = set()  # the trials of the batch being asked

        def tried() -> dict:
            """Designs evaluated, being evaluated or refused: key -> trial number."""
            out_ = {}
            for t in study.get_trials(deepcopy=False):
                if "duplicate_of" in t.user_attrs or t.user_attrs.get("interrupted"):
                    continue
                if t.state in (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.FAIL) or t.number in pending:
                    out_.setdefault(design_key(t.params), t.number)
            return out_

        n_parallel = int(table.get("parallel_trials") or 1)
        n_asked, max_asked = 0, 20 * budget + len(space or ())  # a discrete space smaller than the budget ends
        n_evaluated = 0
        # a local pool forks per trial: compile the kernels once here for every worker to inherit
        compiled = {"pending": isinstance(executor, str) and executor == "local" and n_workers != 1}
        ex_ctx = OnDemand(executor_for(executor, n_workers=n_workers, scheduler=scheduler)) \
            if isinstance(executor, str) else OnDemand(executor, borrowed=True)
        with ex_ctx as ex:
            while counted() < budget and n_asked < max_asked:
                batch: list = []
                pending.clear()
                while len(batch) < min(n_parallel, budget - counted()) and n_asked < max_asked:
                    trial = study.ask()
                    n_asked += 1
                    params = {v.key: v.suggest(trial) for v in variables}
                    seen = tried()
                    twin = seen.get(design_key(params))
                    if twin is None:
                        batch.append((trial, params))
                        pending.add(trial.number)
                        continue
                    # a design tried before: no record, no budget; failed for the sampler (no second
                    # weight on one point) and, on a finite space, the nearest untried design queued
                    trial.set_user_attr("duplicate_of", twin)
                    study.tell(trial, state=optuna.trial.TrialState.FAIL)
                    if space is not None:
                        from .screening import nearest_untried

                        nearest = nearest_untried(space, variables, params, set(seen))
                        if nearest is None:
                            break  # every design tried
                        study.enqueue_trial(nearest, skip_if_exists=False)
                if not batch:
                    if space is not None and len(tried()) >= len(space):
                        break
                    continue
                try:
                    rows = _evaluate(data, [p for _, p in batch], source=str(path), overrides=overrides, store=out,
                                     executor=ex, compiled=compiled)
                except InputError:
                    rows = []
                    for trial, params in batch:  # find the design the input layer refuses: one at a time
                        try:
                            rows.append(_evaluate(data, [params], source=str(path), overrides=overrides, store=out,
                                                  executor=ex)[0])
                        except InputError as exc:  # a design the input layer refuses: a failed trial, said why
                            rows.append(exc)
                for (trial, params), row in zip(batch, rows):
                    n_evaluated += 1
                    if isinstance(row, InputError):
                        trial.set_user_attr("error", str(row))
                        study.tell(trial, state=optuna.trial.TrialState.FAIL)
                        logger.warning("trial %d (%s) refused: %s", trial.number, params, row)
                        _write_trials(study, out, variables, names, constraints)
                        continue
                    _tell(study, trial, row, names, directions, constraints)
                    frame = _write_trials(study, out, variables, names, constraints)
                    if on_trial is not None:
                        on_trial(frame.iloc[-1].to_dict() if len(frame) else {})
                _corrected_start(study, out, constraints, n_warm, tried, space is not None)
        frame = _write_trials(study, out, variables, names, constraints)
        best = best_design(frame, variables, names, directions, constraints)
        from ..output import write_json

        write_json(out / BEST, _plain(best))
        result = None
        if best.get("params") is not None:
            best_spec = parse_study(trial_data(data, best["params"]), source=str(path), overrides=overrides)
            result = Study(best_spec).run(out=out, executor=executor, n_workers=n_workers, scheduler=scheduler,
                                          report=report)
    return OptimisationResult(trials=frame, best=best, n_evaluated=n_evaluated, study=result)


def _plain(value):
    from ..output import plain_json

    return plain_json(value, nonfinite="null")


def _write_trials(study, out: Path, variables: list[Variable], names: list[str], constraints: dict) -> pd.DataFrame:
    """``trials.csv`` of every trial of the stored study (atomically)."""
    import optuna

    from ..output import atomic_write

    rows = []
    for t in study.get_trials(deepcopy=False):
        if t.state not in (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.FAIL):
            continue
        if t.state == optuna.trial.TrialState.FAIL and t.user_attrs.get("interrupted"):
            continue  # queued again: its rerun is the row
        if "duplicate_of" in t.user_attrs:
            continue  # a design proposed again: not evaluated (its first trial is the row)
        row: dict[str, Any] = {"trial": t.number, "state": t.state.name.lower()}
        for v in variables:
            row[v.key] = t.params.get(v.key)
        values = t.values if t.values is not None else [math.nan] * len(names)
        undefined = set((t.user_attrs.get("objective_undefined") or "").split(", "))
        for n, val in zip(names, values):
            row[f"objective.{n}"] = math.nan if n in undefined else val
        for column in constraints:
            row[column] = t.user_attrs.get(column)
        for i, column in enumerate(constraints):
            cons = t.user_attrs.get("constraints")
            row[f"constraint.{column}"] = cons[i] if cons else math.nan
        row["feasible"] = bool(t.user_attrs.get("feasible", False))
        for k in ROW_COLUMNS:
            if k not in row:
                row[k] = t.user_attrs.get(k)
        row["n_computed"] = t.user_attrs.get("n_computed")
        row["n_reused"] = t.user_attrs.get("n_reused")
        row["error"] = t.user_attrs.get("error", "")
        row["records"] = t.user_attrs.get("records", "")
        rows.append(row)
    frame = pd.DataFrame(rows)
    atomic_write(out / TRIALS, lambda tmp: frame.to_csv(tmp, index=False))
    return frame


def best_design(trials: pd.DataFrame, variables: list[Variable], names: list[str], directions: list[str],
                constraints: dict) -> dict:
    """The best feasible design of ``trials.csv`` (one objective) or its feasible Pareto front.

    Without a feasible trial: the trial of least total violation, with the constraints it
    misses and by how much (``reason``).
    """
    done = trials[trials["state"] == "complete"] if len(trials) else trials
    out: dict[str, Any] = {"objectives": names, "directions": directions, "n_trials": int(len(trials)),
                           "n_feasible": int(done["feasible"].sum()) if len(done) else 0, "params": None}
    if done.empty:
        out["reason"] = "no trial finished"
        return out
    cols = [f"objective.{n}" for n in names]
    feasible = done[done["feasible"] & done[cols].notna().all(axis=1)]
    if len(feasible):
        if len(names) == 1:
            sign = 1.0 if directions[0] == "maximize" else -1.0
            pick = feasible.loc[(sign * feasible[cols[0]].astype(float)).idxmax()]
            out["reason"] = f"the best {names[0]} among the {len(feasible)} feasible trials"
        else:
            front = feasible[pareto_mask(feasible[cols].to_numpy(dtype=float), directions)]
            out["pareto_trials"] = [int(t) for t in front["trial"]]
            pick = front.loc[front[cols[0]].astype(float).idxmax() if directions[0] == "maximize"
                             else front[cols[0]].astype(float).idxmin()]
            out["reason"] = (f"the feasible Pareto front has {len(front)} trials; shown: its best {names[0]}")
        out["feasible"] = True
    else:
        ccols = [f"constraint.{c}" for c in constraints]
        total = done[ccols].clip(lower=0).sum(axis=1) if ccols else pd.Series(0.0, index=done.index)
        pick = done.loc[total.idxmin()]
        missed = []
        for c, (side, b) in ((c, next(iter(v.items()))) for c, v in constraints.items()):
            value = _number(pick.get(c))
            if math.isnan(value) or (value < b if side == "min" else value > b):
                missed.append(f"{c} {'>=' if side == 'min' else '<='} {b:g}: {value:.4g}")
        out["feasible"] = False
        out["reason"] = ("no trial within the bounds meets every constraint; the least-violating trial misses "
                         + "; ".join(missed))
    out["trial"] = int(pick["trial"])
    out["params"] = {v.key: _plain_attr(pick[v.key]) for v in variables}
    out["values"] = {n: _plain_attr(pick[f"objective.{n}"]) for n in names}
    out["design"] = {k: _plain_attr(pick.get(k)) for k in (*ROW_COLUMNS, *constraints) if k in pick}
    return out
