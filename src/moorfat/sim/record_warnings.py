"""Warnings a record carries in its summary (``summary["warnings"]``).

:func:`contact_warnings`: a record with end-stop or slack contacts on a rigid
(inextensible) line has tension peaks set by the contact model alone (the stop law and the
time step: the study's damper stop gives ``C_stop v``, 100-300 MN), not by a line; with a
line's axial stiffness in series (``device.tether_material`` or ``tether_stiffness``) the
peak is about ``v sqrt(k_s m_eff)`` (model.md section 5b).
"""

from __future__ import annotations

__all__ = ["RIGID_CONTACT_WARNING", "contact_warnings"]

#: The warning a record with stop or slack contacts on a rigid (inextensible) line carries.
RIGID_CONTACT_WARNING = (
    "rigid line with {what}: its tension peaks are set by the contact model alone (stop law and time step), not "
    "by a line; describe the tether (device.tether_material, or tether_stiffness = EA) for peaks a line can have")


def contact_warnings(point, stop_hits: float, slack_events: float) -> list[str]:
    """Warnings of a record: stop or slack contacts on a rigid line (:data:`RIGID_CONTACT_WARNING`).

    Parameters
    ----------
    point : moorfat.model.statics.OperatingPoint
    stop_hits, slack_events : float
        Counts of stop contacts and slack events of the record [-].

    Returns
    -------
    list of str
        Empty without a warning.
    """
    if point.device.tether_ea is not None or not (stop_hits > 0 or slack_events > 0):
        return []
    what = " and ".join(t for t, n in ((f"{int(stop_hits)} stop contact(s)", stop_hits),
                                        (f"{int(slack_events)} slack event(s)", slack_events)) if n > 0)
    return [RIGID_CONTACT_WARNING.format(what=what)]
