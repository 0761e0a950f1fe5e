"""Checks of a study before it runs, building nothing (move 5 of the design).

:func:`check_study` returns every problem of an expanded study without simulating: the
validation rules of each configuration's record (:func:`moorfat.inputs.validation.check_record`:
tether against the water column, time step against the fastest pole and the contact time,
record length against the ramp), the spectrum band rules for every sea state (on the first
configuration: the band does not depend on the device), and the memory budget of the
workers holding one record each and of the largest BEM problem. :func:`estimate_study`
gives the steps and the computing time to expect.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["StudyEstimate", "estimate_study", "check_study"]


@dataclass(frozen=True)
class StudyEstimate:
    """What a study will cost.

    Attributes
    ----------
    n_records : int
    n_steps : float
        Time steps of all records [-].
    seconds : float
        Estimated computing time of the records on one core [s].
    record_bytes : int
        Memory of the largest record [bytes].
    """

    n_records: int
    n_steps: float
    seconds: float
    record_bytes: int


def estimate_study(records) -> StudyEstimate:
    """Steps, time and memory of a list of records, estimated from their settings alone."""
    from ..inputs.budget import estimate_run

    cache: dict = {}
    steps = seconds = 0.0
    largest = 0
    for r in records:
        key = (r.settings, r.waves.kind)
        if key not in cache:
            cache[key] = estimate_run(r)[0]
        est = cache[key]
        steps += est.n_steps
        seconds += est.seconds
        largest = max(largest, est.bytes)
    return StudyEstimate(n_records=len(records), n_steps=steps, seconds=seconds, record_bytes=largest)


def check_study(study, records, *, max_memory: int | None = None, workers: int = 1) -> list:
    """Every problem of a study's records (a list of :class:`moorfat.errors.Problem`).

    Parameters
    ----------
    study : moorfat.studies.Study
    records : list of RecordSpec
        :meth:`moorfat.studies.Study.expand`'s records.
    max_memory : int, optional
        A user's limit [bytes] (``--max-memory``).
    workers : int
        Records held at once.
    """
    from ..inputs.budget import check_budget, estimate_run
    from ..inputs.validation import check_record

    problems = []
    by_conf: dict[str, list] = {}
    for r in records:  # labels are "cNNN-ss...": the configuration first
        by_conf.setdefault(r.label.split("-", 1)[0], []).append(r)
    chosen = []
    for i, recs in enumerate(by_conf.values()):
        # every sea state and tide of the first configuration (the band rules depend on the
        # waves), one record of each other configuration (the device rules)
        chosen += recs if i == 0 else recs[:1]
    for r in chosen:
        for p in check_record(r):
            problems.append(type(p)(f"{r.label}: {p.message}" if r.label else p.message, p.key, p.value, p.rule,
                                    p.source or study.spec.source))
    if records:
        largest = max(records, key=lambda r: r.settings.duration / r.settings.dt)
        rec, bem = estimate_run(largest)
        problems += check_budget(rec, bem, max_memory=max_memory, workers=workers, source=study.spec.source,
                                 n_records=len(records))
    return problems
