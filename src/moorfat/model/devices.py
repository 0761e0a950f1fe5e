"""Device definition: the hardware of one taut-moored point absorber.

A :class:`Device` is a frozen, picklable description of the floater, the tether, the
seabed power unit (spring + PTO damper) with its end stops, and the control (model.md
sections 1 and 4). It holds nothing about the water: the depth, the level, the density
and gravity are an :class:`moorfat.model.environment.Environment`, and the static state
of the device in its water (mass when it is derived, equilibrium immersion, pretension
and tether length at a tide level, the translator's position against the stops) is an
:class:`moorfat.model.statics.OperatingPoint` computed by
:func:`moorfat.model.statics.equilibrium`.

The device is described at its *design point*, the mean level of the environment it is
used in: ``immersion``, ``pretension`` and ``tether_length`` are their values there, and
the stroke limits are the free travel from the translator's static position there.

Constructors assume valid values (the schema of :mod:`moorfat.inputs.schema` checks every
key's type and range); a device raises :class:`moorfat.errors.InputError` with its key
only where its own description is incomplete (a mode that does not exist, end stops
without a travel).
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass, field, replace

from ..errors import InputError
from .geometry import FileHull, Floater

TETHER_MODELS = ("coupled", "decoupled", "moordyn")
HYDROSTATICS_MODELS = ("nonlinear", "linear")
END_STOP_LAWS = ("none", "spring_damper", "damper", "progressive")
CONTROLS = ("none", "latching")
#: Survival settings of the PTO above the operating limit (:meth:`Device.in_survival`).
SURVIVAL_SETTINGS = ("damping", "locked")
#: Device fields of survival mode; left out of a record's key when no limit is set.
SURVIVAL_FIELDS = ("survival_hm0", "survival_setting", "survival_damping")
LOCK_MODELS = ("kinematic", "damper")


@dataclass(frozen=True)
class Device:
    """A single-tether, Earth-reacting point absorber.

    Parameters
    ----------
    floater : Floater or FileHull
        Hull shape (or, for coefficients from a BEM file, the statics of its waterline).
    immersion : float
        Depth of the floater centre below the calm free surface at the design point [m],
        positive down (0 = centre at the surface). With ``mass`` given, this is the
        nominal value and the equilibrium immersion follows from the mass
        (:func:`moorfat.model.statics.equilibrium`).
    tether_length : float
        Length ``L`` of the line from the seabed unit to the fairlead at rest, at the
        design point [m].
    pretension : float
        Static tether tension ``F_p`` = buoyancy - weight at the design point [N].
    spring_stiffness : float
        Power-unit spring ``K`` [N/m].
    pto_damping : float
        PTO damping coefficient ``C_pto`` [N s/m] (linear) or [N (s/m)^n] (power law).
    pto_exponent : float
        Exponent ``n`` of the PTO law ``C_pto |ell'|^n sign(ell')``; 1 = linear.
    mass : float or None
        Floater mass [kg]; ``None`` derives it at the design point from the displacement
        and the pretension, ``m = rho V(immersion) - F_p / g``.
    power_unit_height : float
        Height of a seabed power unit the line starts from [m].
    fairlead_offset : float
        Distance of the fairlead below the floater centre [m] (the line is attached at the
        bottom of a cylinder). Translation-only model: it only enters the depth check.
    tether_model : str
        ``"coupled"`` (exact geometry, default), ``"decoupled"`` (the study's linear
        form: heave ``K z + C z'``, surge pendulum ``F_p x / L``) or ``"moordyn"`` (the
        described tether as a MoorDyn lumped-mass line coupled to the floater and to a
        translator of mass ``translator_mass``, :func:`moorfat.sim.moordyn.simulate_moordyn`;
        needs ``tether_material`` and the optional extra ``moorfat[moordyn]``).
    hydrostatics : str
        ``"nonlinear"`` (instantaneous submerged volume, default) or ``"linear"``
        (``rho g S z``).
    end_stop_law : str
        ``"none"`` (default), ``"spring_damper"`` (stiff linear buffer contact),
        ``"damper"`` (the study's very large damper while past the stop) or
        ``"progressive"`` (a built stop: the force-compression table ``end_stop_table``,
        with the optional damping ``end_stop_table_damping``). Every law acts in series
        with the line's compliance when the line is elastic (``tether_stiffness`` or a
        ``tether_material``).
    stroke_up, stroke_down : float or None
        Free PTO travel above and below the static position before a stop engages [m]
        (their sum, the travel, must be positive; one of them <= 0 means the static
        position rests on that stop). All stroke limits describe the design point; the
        stops are fixed in the power unit, so at a tide level the free travel follows
        the translator's static position (:func:`moorfat.model.statics.equilibrium`).
    stroke_total : float or None
        Travel between the stops, symmetric about the mean-level static position [m]
        (``reference_devices.toml``: 2.5 m).
    end_stop_height : float
        Height of each stop [m] (enters the travel derived from the stator height).
    stator_height : float or None
        Stator height [m]; with it the travel is ``F_p / K - 2 end_stop_height - stator_height``.
    end_stop_damping : float
        Damping of the ``"damper"`` law [N s/m] (the study: 5.0e7).
    contact_stiffness : float
        Stiffness of the ``"spring_damper"`` stop buffer [N/m]; default 1.0e8 (a 1 m/s
        impact of the 7.5 m floater on an inextensible line compresses it about 0.11 m,
        within the 0.15 m stop height).
    contact_damping_ratio : float
        Damping of the contact as a fraction of critical for the heave mass [-] (0.1).
    end_stop_table : str or None
        The ``"progressive"`` stop's force-compression law: a key of the bundled
        ``sn_curves/end_stops.toml`` (``"uu-wec-moody"``, the Uppsala WEC's stop) or a
        TOML file ``path#key`` of the same layout (:mod:`moorfat.lines.end_stops`).
    end_stop_table_damping : float or None
        Damping of the ``"progressive"`` stop while compressed [N s/m]; ``None`` = the
        table's own (0 for the Uppsala stop).
    tether_stiffness : float or None
        Axial stiffness ``EA`` of the tether [N], in series with the power unit: tension
        ``T = F_p + (EA / L)(ell - s)`` (never negative), the massless translator ``s``
        moving so that spring + PTO + stops balance ``T`` (needs ``pto_damping > 0``).
        Snatch peaks (stop contact and re-tightening) are then set by the line's real
        stiffness. ``None`` = inextensible (the study, default) unless a
        ``tether_material`` is given; given with one, it is the user's EA.
    tether_material : str or None
        The tether described as a line (:func:`moorfat.lines.materials.line_type`):
        ``"studless-chain"``, ``"studlink-chain"``, ``"wire-rope"``, ``"polyester"``,
        ``"nylon"``, ``"hmpe"`` or ``"user"``; its EA (synthetic ropes: the dynamic EA at
        the design pretension), mass per length and MBS come from the cited data file
        ``sn_curves/line_materials.toml`` and a ``[[fatigue.components]]`` table with
        ``line = "tether"`` is its fatigue component. ``None``: no line description.
    tether_diameter : float or None
        Nominal diameter of the described tether [m].
    tether_grade : str or None
        Chain grade (``"R3"`` ... ``"R5"``) of a chain tether.
    tether_mbs, tether_mass : float or None
        User values where the data has none (``"user"`` lines, or to override): MBS [N],
        mass per length in air [kg/m].
    translator_mass : float or None
        Moving mass of the power unit's translator [kg]; only the MoorDyn tether uses it
        (moorfat's own line has a massless translator). Required with ``"moordyn"``.
    tether_segments : int
        Segments of the MoorDyn line [-] (default 20).
    loss_factor : float
        Effective / absorbed PTO power [-] (1 = lossless; the study: 0.5).
    rated_power : float
        Cap of the effective power [W] (inf = none).
    control : str
        ``"none"`` or ``"latching"`` (model.md section 6).
    latch_threshold : float
        Smallest single-wave amplitude that is latched [m] (1 m in the study; regular
        waves are latched whatever their amplitude if set to 0).
    lock_model : str
        ``"kinematic"`` (heave held, default) or ``"damper"`` (``lock_damping``).
    lock_damping : float
        Damping of the damper lock [N s/m].
    slow_drift : bool
        Add the wave-by-wave slow-drift surge force (model.md section 6).
    drift_coefficients : str
        Reflection-coefficient table: ``"hemisphere"`` (bundled) or a CSV path
        (columns ``omega_rad_s, c_refl``).
    survival_hm0 : float or None
        Operating limit [m]: in an irregular sea of larger Hm0 the device is in survival
        mode (:meth:`in_survival`: control off, the PTO at its survival setting, the
        stops as built) and no energy is counted. The limit is the user's: the public
        summaries of IEC TS 62600-2 name survival load cases but set no limit. ``None``
        (default): no survival mode.
    survival_setting : str
        ``"damping"`` (the PTO at ``survival_damping``) or ``"locked"`` (the translator
        held by the damper lock: PTO damping ``lock_damping``).
    survival_damping : float or None
        Linear PTO damping of the ``"damping"`` survival setting [N s/m].
    name : str
        Label.
    description : str
        Free text (not compared).
    """

    floater: Floater | FileHull
    immersion: float
    tether_length: float
    pretension: float
    spring_stiffness: float
    pto_damping: float
    pto_exponent: float = 1.0
    mass: float | None = None
    power_unit_height: float = 0.0
    fairlead_offset: float = 0.0
    tether_model: str = "coupled"
    hydrostatics: str = "nonlinear"
    end_stop_law: str = "none"
    stroke_up: float | None = None
    stroke_down: float | None = None
    stroke_total: float | None = None
    end_stop_height: float = 0.0
    stator_height: float | None = None
    end_stop_damping: float = 5.0e7
    contact_stiffness: float = 1.0e8
    contact_damping_ratio: float = 0.1
    end_stop_table: str | None = None
    end_stop_table_damping: float | None = None
    tether_stiffness: float | None = None
    tether_material: str | None = None
    tether_diameter: float | None = None
    tether_grade: str | None = None
    tether_mbs: float | None = None
    tether_mass: float | None = None
    translator_mass: float | None = None
    tether_segments: int = 20
    loss_factor: float = 1.0
    rated_power: float = math.inf
    control: str = "none"
    latch_threshold: float = 1.0
    lock_model: str = "kinematic"
    lock_damping: float = 1.0e7
    slow_drift: bool = False
    drift_coefficients: str = "hemisphere"
    survival_hm0: float | None = None
    survival_setting: str = "damping"
    survival_damping: float | None = None
    name: str = "device"
    description: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        for key, allowed in (("tether_model", TETHER_MODELS), ("hydrostatics", HYDROSTATICS_MODELS),
                             ("end_stop_law", END_STOP_LAWS), ("control", CONTROLS), ("lock_model", LOCK_MODELS)):
            if getattr(self, key) not in allowed:
                raise InputError(f"allowed: {', '.join(allowed)}", key=f"device.{key}", value=getattr(self, key),
                                 rule="choice")
        if self.end_stop_law != "none":
            self.stroke_limits  # raises if the travel is not defined
        if self.end_stop_law == "progressive":
            self.stop_table  # raises if the table is missing or malformed
        if self.tether_material is not None:
            self.tether_line  # raises if the description is incomplete
        elif self.tether_diameter is not None or self.tether_grade is not None:
            raise InputError("a tether diameter or grade needs device.tether_material", key="device.tether_material",
                             rule="missing")
        if self.tether_model == "moordyn":
            if self.tether_material is None:
                raise InputError('tether_model = "moordyn" needs the tether described as a line (device.'
                                 'tether_material, tether_diameter, tether_grade)', key="device.tether_material",
                                 rule="missing")
            if self.translator_mass is None:
                raise InputError('tether_model = "moordyn" needs the translator\'s moving mass [kg]',
                                 key="device.translator_mass", rule="missing")

        self._check_survival()

    def _check_survival(self) -> None:
        if self.survival_setting not in SURVIVAL_SETTINGS:
            raise InputError(f"allowed: {', '.join(SURVIVAL_SETTINGS)}", key="device.survival_setting",
                             value=self.survival_setting, rule="choice")
        limit = self.survival_hm0
        if limit is None:
            if self.survival_damping is not None or self.survival_setting != "damping":
                raise InputError("a survival setting needs the operating limit device.survival_hm0 [m] above which "
                                 "the device goes to it; the limit is yours (no public standard sets one)",
                                 key="device.survival_hm0", value=None, rule="survival")
            return
        if isinstance(limit, bool) or not (isinstance(limit, int | float) and math.isfinite(limit) and limit > 0):
            raise InputError("must be an operating limit Hm0 > 0 [m], the user's (no public standard sets one)",
                             key="device.survival_hm0", value=limit, rule="survival")
        if self.survival_setting == "damping":
            c = self.survival_damping
            if c is None or isinstance(c, bool) or not (math.isfinite(c) and c >= 0):
                raise InputError('survival_setting = "damping" needs the survival PTO damping >= 0 [N s/m] (or '
                                 'survival_setting = "locked")', key="device.survival_damping", value=c,
                                 rule="survival")

    def survives(self, hm0: float | None) -> bool:
        """Whether a sea of significant wave height ``hm0`` [m] is above the operating limit."""
        return self.survival_hm0 is not None and hm0 is not None and float(hm0) > float(self.survival_hm0)

    def in_survival(self) -> Device:
        """The device in survival mode: control off, a linear PTO at the survival damping
        (``"locked"``: ``lock_damping``), stroke limits, stops, line and spring as built."""
        c = self.lock_damping if self.survival_setting == "locked" else self.survival_damping
        return replace(self, control="none", pto_damping=float(c), pto_exponent=1.0)

    @property
    def tether_line(self):
        """The described tether, :class:`moorfat.lines.materials.LineType`, or ``None`` (no ``tether_material``)."""
        if self.tether_material is None:
            return None
        return _line(self.tether_material, self.tether_diameter, self.tether_grade, self.tether_mbs,
                     self.tether_stiffness, self.tether_mass)

    @property
    def tether_ea(self) -> float | None:
        """Axial stiffness EA the simulation uses [N]; ``None`` = inextensible (rigid) line.

        ``tether_stiffness`` where given (the user's value), else the described line's EA
        (synthetic ropes: the dynamic EA ``alpha MBS + beta F_p`` at the design
        pretension, :meth:`moorfat.lines.materials.LineType.dynamic_ea`).
        """
        if self.tether_stiffness is not None:
            return float(self.tether_stiffness)
        line = self.tether_line
        if line is None:
            return None
        return float(line.dynamic_ea(min(max(self.pretension, 0.0), line.mbs)))

    @property
    def stop_table(self):
        """The ``"progressive"`` stop's :class:`moorfat.lines.end_stops.StopTable` (None for the other laws)."""
        if self.end_stop_law != "progressive":
            return None
        if self.end_stop_table is None:
            raise InputError('the progressive stop needs its force-compression table: a key of '
                             'sn_curves/end_stops.toml (e.g. "uu-wec-moody") or path#key',
                             key="device.end_stop_table", rule="missing")
        from ..lines.end_stops import load_stop_table

        return load_stop_table(self.end_stop_table, key="device.end_stop_table")

    @property
    def stroke_limits(self) -> tuple[float, float]:
        """PTO stroke at which the lower and upper stops engage at the design point, ``(lower, upper)`` [m].

        From ``stroke_up`` / ``stroke_down``, else ``stroke_total`` (symmetric), else the
        stator height: ``(F_p / K - 2 end_stop_height - stator_height) / 2`` each way
        (model.md section 5). ``(-inf, inf)`` without end stops.

        Raises
        ------
        InputError
            End stops whose travel is not given or not positive (key ``device.stroke_*``
            or ``device.stator_height``, rule ``stroke``).
        """
        if self.end_stop_law == "none":
            return (-math.inf, math.inf)
        if self.stroke_up is not None or self.stroke_down is not None:
            if self.stroke_up is None or self.stroke_down is None:
                missing = "stroke_down" if self.stroke_down is None else "stroke_up"
                raise InputError("give both stroke_up and stroke_down [m]", key=f"device.{missing}", rule="stroke")
            if not (math.isfinite(self.stroke_up) and math.isfinite(self.stroke_down)
                    and self.stroke_up + self.stroke_down > 0):
                raise InputError(f"with stroke_down = {self.stroke_down!r}: need finite values with a positive "
                                 "travel stroke_up + stroke_down [m]", key="device.stroke_up", value=self.stroke_up,
                                 rule="stroke")
            # one of them <= 0: the static position is at or past that stop (a tide case of
            # a short stroke, see moorfat.model.statics); valid, and the run shows it
            return (-float(self.stroke_down), float(self.stroke_up))
        if self.stroke_total is not None:
            if not self.stroke_total > 0:
                raise InputError("must be a positive travel [m]", key="device.stroke_total", value=self.stroke_total,
                                 rule="stroke")
            return (-0.5 * self.stroke_total, 0.5 * self.stroke_total)
        if self.stator_height is not None:
            if self.spring_stiffness <= 0:
                raise InputError("needs spring_stiffness > 0 to derive the travel", key="device.stator_height",
                                 value=self.stator_height, rule="stroke")
            total = self.pretension / self.spring_stiffness - 2 * self.end_stop_height - self.stator_height
            if total <= 0:
                raise InputError(f"leaves no travel (F_p/K - 2 h_stop - h_stator = {total:.3f} m)",
                                 key="device.stator_height", value=self.stator_height, rule="stroke")
            return (-0.5 * total, 0.5 * total)
        raise InputError("give stroke_total, stroke_up and stroke_down, or stator_height", key="device.end_stop_law",
                         value=self.end_stop_law, rule="stroke")

    def with_(self, **changes) -> "Device":
        """Copy with hardware fields replaced (:func:`dataclasses.replace`)."""
        return replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain-data description of the hardware (the floater by its key).

        The device as seen at an operating point (with its water depth, mass and
        equilibrium immersion, as records echo it) is
        :meth:`moorfat.model.statics.OperatingPoint.device_dict`.
        """
        d = asdict(self)
        d["floater"] = self.floater.key()
        return d


@functools.lru_cache(maxsize=64)
def _line(material, diameter, grade, mbs, ea, mass):
    from ..lines.materials import line_type

    if diameter is None:
        raise InputError("the described tether needs its nominal diameter [m]", key="device.tether_diameter",
                         rule="missing")
    extra = {"hydrodynamic_diameter": diameter} if material == "user" else {}
    try:
        return line_type(material, diameter, grade, mbs=mbs, ea=ea, mass=mass, **extra)
    except InputError as exc:
        keys = {"material": "tether_material", "diameter": "tether_diameter", "grade": "tether_grade",
                "mbs": "tether_mbs", "ea": "tether_stiffness", "mass": "tether_mass"}
        key = keys.get(exc.key or "", "tether_material")
        raise InputError(exc.reason, key=f"device.{key}", value=exc.value, rule=exc.rule) from None
