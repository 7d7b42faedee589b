"""Stroke sizing: the least stroke of each gear at which every landing case passes, beside the textbook estimate.

The simulator's answer is found by bisection: the stroke of one gear type (nose,
or the main gears together) is both its strut's end stop and the airframe's
available stroke, the other gear keeps a stroke long enough never to bottom, and
every case is flown again (the level-nose-clear attitude held at the design's).
A design that fails some case at any stroke (its loads or load factor are too
high whatever the stroke) cannot be sized to pass: then the least stroke at which
it fails nothing more than it fails with the long stroke is reported, with those
failures.

The textbook estimate (Currey 1988 ch. 5, Raymer 2018 §11.4) is

    S = E / (η·λ·L),   E = ½·(W/g)·V² − η_t·(λL)²/k_t

for each symmetric (level) case, the largest of them: ``E`` the kinetic energy of
the gear's static share ``W`` of the case's weight less what its tyre (stiffness
``k_t``, efficiency ``η_t = 0.47``) absorbs at that load, ``η = 0.8`` the shock
absorber's efficiency (an oleo), ``L`` the gear's limit load and ``λ`` the fraction
of it the gear may use: in a limit landing the load factor caps the gears' total
reaction at ``(n_limit − 1)·weight`` (lift equal to weight), so each gear at its
share, ``λ = min(1, (n_limit − 1)·W/L)``; in the reserve-energy landing
``λ`` = the ultimate factor. Lift equal to weight: gravity does no net work.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from activegear.certify.cases import CASES, CertifySettings
from activegear.certify.limits import mass_factor, required_limits, static_loads
from activegear.config.schema import Aircraft, Design, GearDesign, GearStrokes, MeteringPin, OleoStrut
from activegear.constants import ATMOSPHERIC_PRESSURE, GRAVITY
from activegear.model.laws import gas_force, gas_stiffness, on_arrays, orifice_area_for, stroke_at_gas_force
from activegear.model.laws import textbook_stroke as textbook_stroke_law
from activegear.model.oleo import SizingAssumptions
from activegear.model.touchdown import OLEO_STOP_FACTOR

#: gear type -> the gears it is (indices nose 0, left 1, right 2)
GEAR_TYPES = {"nose": (0,), "main": (1, 2)}


@dataclass(frozen=True)
class StrokeSizing:
    """The sized stroke of one gear type of one design.

    Attributes
    ----------
    design : str
    gear : str
        ``"nose"`` or ``"main"``.
    stroke : float or None
        Least stroke [m] at which the design passes every case (``passes``) or fails
        nothing beyond ``remaining``; None if no stroke up to ``longest`` does.
    passes : bool
        Every case passes at ``stroke``.
    remaining : list of str
        The failures the design keeps at any stroke.
    longest : float
        Upper end of the bisection [m]: a stroke the gear does not bottom at (an oleo
        strut: just below its gas column's length).
    textbook : float
        The estimate ``E/(η·λ·L)`` [m].
    textbook_case : str
        The case that sets it.
    available : float
        The aircraft's available stroke [m].
    """

    design: str
    gear: str
    stroke: float | None
    passes: bool
    remaining: list[str]
    longest: float
    textbook: float
    textbook_case: str
    available: float

    def to_dict(self) -> dict:
        """The sizing of one gear.

        Returns
        -------
        dict
            JSON-safe: SI units, ``None`` where there is no finite value.
        """
        return {"design": self.design, "gear": self.gear, "stroke": self.stroke, "passes": self.passes,
                "remaining_failures": list(self.remaining), "textbook_stroke": self.textbook,
                "textbook_case": self.textbook_case, "available_stroke": self.available}


def textbook_stroke(aircraft: Aircraft, gear: int, assume: SizingAssumptions = SizingAssumptions()):
    """The estimate ``S = E/(η·λ·L)`` of gear ``gear`` (index) over the symmetric cases: ``(S [m], case name)``.

    Parameters
    ----------
    aircraft : Aircraft
        With its masses and ``[limits]``.
    gear : int
        0 nose, 1 left, 2 right.
    assume : SizingAssumptions, optional
        Efficiency, load factor and the other assumptions of the textbook sizing.

    Returns
    -------
    tuple of (float, str)
        The stroke [m] and the case that needs it.
    """
    limits = required_limits(aircraft)
    load = limits.limit_load.as_tuple()[gear]
    kt = aircraft.tyre_stiffness.as_tuple()[gear]
    best = (-math.inf, "")
    for case in CASES:
        if case.attitude != "level":
            continue
        weight = static_loads(aircraft, mass_factor(aircraft, case.mass))[gear]
        fraction = limits.ultimate_factor if case.reserve else min(1.0, (limits.limit_load_factor - 1) * weight / load)
        stroke = textbook_stroke_law(weight, case.sink_speed, fraction * load, kt, assume.efficiency,
                                     assume.tyre_efficiency, GRAVITY)
        best = max(best, (float(stroke), case.name))
    return best


def _with_stroke(aircraft: Aircraft, design: Design, gear: str, stroke: float, other: dict[str, float]):
    """Aircraft and design with ``gear``'s available stroke and end stop at ``stroke``, the other's at ``other``."""
    strokes = dict(other, **{gear: stroke})
    limits = aircraft.limits
    available = GearStrokes(strokes["nose"], strokes["main"], strokes["main"])
    ac = replace(aircraft, limits=replace(limits, stroke=available))
    d = replace(design, nose=replace(_own_stop(design.nose), stroke=strokes["nose"]),
                main=replace(_own_stop(design.main), stroke=strokes["main"]))
    return ac, d


def _own_stop(gear: GearDesign) -> GearDesign:
    """``gear`` with its bottom stop's default stiffness stated: an oleo strut's is derived from its gas at full
    stroke, which a trial stroke near the end of the gas column would make unboundedly stiff."""
    if gear.type != "oleo" or not math.isnan(gear.stop_stiffness):
        return gear
    o = gear.oleo
    ks = 0.0 if math.isnan(gear.ks) else gear.ks
    full = gas_stiffness(gear.stroke, o.piston_area, o.gas_pressure, o.gas_volume, o.polytropic_index)
    return replace(gear, stop_stiffness=float(OLEO_STOP_FACTOR * (ks + full)))


#: the gas load [x the limit load] at whose stroke size_strokes starts its bisection
LONGEST_LOAD = 3.0


def _longest(aircraft: Aircraft, design: Design, settings: CertifySettings, nose_clear: float) -> dict[str, float]:
    """For each gear type a stroke its strut never bottoms at in any case [m].

    An oleo strut's: where its gas alone carries ``LONGEST_LOAD`` times the gear's limit load (no
    case comes near it; nearer the end of the gas column the gas is too stiff to simulate).
    """
    from activegear.certify.run import certify

    limit = required_limits(aircraft).limit_load.as_tuple()
    out = {}
    for gear, d in (("nose", design.nose), ("main", design.main)):
        if d.type != "oleo":
            out[gear] = math.inf
            continue
        o = d.oleo
        load = LONGEST_LOAD * max(limit[i] for i in GEAR_TYPES[gear])
        out[gear] = float(stroke_at_gas_force(load, o.piston_area, o.gas_pressure, o.gas_volume, o.polytropic_index,
                                              ATMOSPHERIC_PRESSURE))
    if all(math.isfinite(v) for v in out.values()):
        return out
    # a linear strut: a little more than the most it strokes with no end stop in the way
    free = {g: (v if math.isfinite(v) else 1e3) for g, v in out.items()}
    ac, d = _with_stroke(aircraft, design, "nose", free["nose"], free)
    used = np.max([c.stroke_max for c in certify(ac, d, settings, nose_clear=[nose_clear]).designs[0].cases], axis=0)
    for gear, index in GEAR_TYPES.items():
        if not math.isfinite(out[gear]):
            out[gear] = float(np.nanmax(used[list(index)])) * 1.01 + 1e-3
    return out


def size_strokes(aircraft: Aircraft, design: Design, settings: CertifySettings = CertifySettings(), *,
                 nose_clear: float | None = None, rtol: float = 1e-4) -> list[StrokeSizing]:
    """The least stroke of the nose and of the main gears at which ``design`` passes every case.

    Parameters
    ----------
    aircraft : Aircraft
        With ``landing_mass``, ``takeoff_mass`` and ``limits``.
    design : Design
    settings : CertifySettings, optional
    nose_clear : float, optional
        Pitch of the level-nose-clear case [deg]; by default the design's (as certify finds it).
    rtol : float, optional
        Relative width of the bisection's final bracket.

    Returns
    -------
    list of StrokeSizing
        Nose, then main.
    """
    from activegear.certify.cases import nose_clear_pitch
    from activegear.certify.run import certify, with_end_stops

    limits = required_limits(aircraft)
    if nose_clear is None:
        nose_clear = (settings.nose_clear_deg if settings.nose_clear_deg is not None
                      else nose_clear_pitch(aircraft, with_end_stops(design, limits), settings))
    longest = _longest(aircraft, design, settings, nose_clear)

    def failures(gear: str, stroke: float) -> set:
        ac, d = _with_stroke(aircraft, design, gear, stroke, longest)
        result = certify(ac, d, settings, nose_clear=[nose_clear]).designs[0]
        return {(c.case.name, f.key): f"{c.case.name}: {f.text}" for c in result.cases for f in c.failures}

    out = []
    for gear, index in GEAR_TYPES.items():
        allowed = failures(gear, longest[gear])
        textbook, which = max(textbook_stroke(aircraft, i) for i in index)
        available = min(limits.stroke.as_tuple()[i] for i in index)
        if any(key[1][0] == "bottomed" for key in allowed):  # bottoms even at the longest stroke
            out.append(StrokeSizing(design.name, gear, None, False, list(allowed.values()), longest[gear],
                                    textbook, which, available))
            continue
        lo, hi = 0.0, longest[gear]
        while hi - lo > rtol * hi:
            mid = 0.5 * (lo + hi)
            if failures(gear, mid).keys() <= allowed.keys():
                hi = mid
            else:
                lo = mid
        out.append(StrokeSizing(design.name, gear, hi, not allowed, list(allowed.values()), longest[gear],
                                textbook, which, available))
    return out


# --- A passive oleo gear sized on the simulated drop test -------------------------------------------------------


class SizingError(RuntimeError):
    """No strut holds the loads: the tyre alone stops the drop, or no stroke within the iterations does."""


#: the drop speeds of the sizing's report [m/s]: 6 ft/s (the take-off-weight case), 10 ft/s (limit), 12 ft/s (reserve)
REPORT_SPEEDS = {"6 ft/s": 1.83, "10 ft/s": 3.05, "12 ft/s": 3.66}
#: a metering pin's stations along the stroke (its table in the design)
PIN_STATIONS = 16
#: the metering pin's smallest area as a fraction of its largest: a pin never closes the orifice, and one whose
#: smallest area is a fifth of its largest is too stiff for the simulator's fixed step (the A320 main gear)
PIN_SMALLEST = 1.0 / 3.0
#: target loads the pin is tuned at (from the allowed load down to PIN_LOWEST of it), and passes at each
PIN_LOADS, PIN_PASSES, PIN_LOWEST = 9, 6, 0.8
#: the fields of GearSizingTargets that size_oleo_gear uses (the textbook's sink speed, tyre efficiency and
#: stroke margin are not: the drops have their own speeds and the simulated tyre)
SIZING_FIELDS = ("efficiency", "load_factor", "load_margin", "static_pressure", "static_ratio", "compressed_ratio",
                 "static_index", "polytropic_index", "stroke_margin", "discharge_coefficient", "oil_density",
                 "rebound_factor", "friction", "friction_velocity")


@dataclass(frozen=True)
class GearSizingTargets(SizingAssumptions):
    """What :func:`size_oleo_gear` must reach, and every value it assumes (SI units, absolute pressures).

    The gas, orifice and friction values are :class:`~activegear.model.oleo.SizingAssumptions`'
    (static pressure 1,500 psi, ratios 1 : 4 : 12, ``polytropic_index`` 1.1 in the impact,
    Cd 0.7, MIL-PRF-5606 oil, rebound factor 4, friction 0.02); its ``load_factor`` N = 1.5
    gives the design load ``N·W`` where the aircraft declares no ``[limits] limit_load``.
    Beside them:

    Attributes
    ----------
    sink_speed, load_factor, tyre_efficiency, margin, static_pressure, static_ratio, compressed_ratio, \
polytropic_index, discharge_coefficient, oil_density, rebound_factor, friction, friction_velocity : float
        As :class:`~activegear.model.oleo.SizingAssumptions` (the textbook's ``sink_speed``,
        ``tyre_efficiency`` and ``margin`` are not used: the drops have their own speeds and tyre).
    efficiency : float
        Shock-absorber efficiency the 10 ft/s drop must reach: 0.85 (a metering-pin strut reaches
        0.80–0.90, Currey ch. 5).
    load_margin : float
        The 10 ft/s drop's peak strut force and ground reaction stay within ``(1 − load_margin)`` of the
        design load: 0.02.
    static_index : float
        Polytropic index of the gas at rest: 1.0, isothermal (the gas has had time to exchange its heat;
        Currey ch. 5). The impact's is ``polytropic_index``.
    stroke_margin : float
        Stroke the 12 ft/s reserve-energy drop must leave unused, as a fraction of the stroke: 0.05.
    """

    efficiency: float = 0.85
    load_margin: float = 0.02
    static_index: float = 1.0
    stroke_margin: float = 0.05

    @property
    def impact_index(self) -> float:
        """Polytropic index of the gas in the impact (``polytropic_index``)."""
        return self.polytropic_index


@dataclass
class OleoGearSizing:
    """A passive oleo gear sized by :func:`size_oleo_gear` (SI units).

    Attributes
    ----------
    gear : {"nose", "main"}
    strut : GearDesign
        The sized strut: its constant compression orifice tuned on the simulated drops and, where
        ``pin_used``, the metering pin tuned on them.
    design_load : float
        The load the 10 ft/s drop may not exceed [N] (``[limits] limit_load`` capped by ``(n_limit − 1)·W``, or
        ``N·W``).
    drop_weight, strut_static_load : float
        ``W`` of the former §25.725(b) [N] and the strut's share of it (less the wheel's weight) [N].
    static_stroke : float
        Stroke at rest under ``strut_static_load`` on the isothermal curve [m].
    static_pressure, extended_pressure, compressed_pressure : float
        Gas pressures at rest, at full extension and at full stroke (isothermal) [Pa].
    pin_stroke, pin_area : ndarray, shape (PIN_STATIONS,)
        Metering-pin profile: orifice area [m²] against stroke [m]: the strut's own where ``pin_used``
        (tuned on the simulated drop, :func:`tune_pin`), else the ideal drop's (:func:`metering_pin`).
    ideal : dict
        The ideal flat-topped 10 ft/s drop: ``stroke`` [m], ``rate`` [m/s] (its closure-rate history),
        ``stroke_used`` [m], ``efficiency`` [1], ``load`` [N], and its pin ``pin_stroke``, ``pin_area``.
    drops : dict of str to DropTestResult
        The sized strut's drops at 6, 10 and 12 ft/s (keys of :data:`REPORT_SPEEDS`).
    history : list of dict
        Each iteration: ``stroke``, ``orifice_area``, ``strut_force_peak`` (10 ft/s), ``efficiency``,
        ``reserve_stroke`` (12 ft/s), ``reserve_bottomed``.
    checks : dict of str to bool
        ``design_load`` (10 ft/s peak strut force and ground reaction within it), ``reserve`` (12 ft/s: no
        bottoming, the stroke margin kept), ``efficiency`` (the 10 ft/s drop reaches the target).
    targets : GearSizingTargets
    pin_used : bool
        The strut has the tuned metering pin (it holds the loads and the reserve and beats the constant orifice).
    pin_history : list of dict
        :attr:`PinTuning.history`.
    constant_orifice : DropTestResult
        The 10 ft/s drop of the strut with the constant orifice alone.
    """

    gear: str
    strut: GearDesign
    design_load: float
    drop_weight: float
    strut_static_load: float
    static_stroke: float
    static_pressure: float
    extended_pressure: float
    compressed_pressure: float
    pin_stroke: np.ndarray
    pin_area: np.ndarray
    ideal: dict
    drops: dict
    history: list
    checks: dict
    targets: GearSizingTargets
    pin_used: bool = False
    pin_history: list = field(default_factory=list)
    constant_orifice: object = None

    @property
    def holds(self) -> bool:
        """Every check holds."""
        return all(self.checks.values())

    @property
    def assumed(self) -> dict[str, float]:
        """The assumed values the sizing used (:data:`SIZING_FIELDS` of ``targets``)."""
        return {k: getattr(self.targets, k) for k in SIZING_FIELDS}


def gas_spring(strut_static_load: float, stroke: float, targets: GearSizingTargets) -> dict[str, float]:
    """Piston area, pressures and volume of a gas spring from its pressure ratios (Currey ch. 5), closed form.

    On the isothermal curve ``p·V = p0·V0`` (the gas at rest, ``static_index`` = 1): the
    static pressure ``p_s`` carries the static load, ``Aa = F_s/(p_s − p_atm)``; the
    ratios give ``p0 = p_s/r_s`` and, full stroke ``S`` compressing the gas to
    ``r_c·p0``, ``V0 = Aa·S·r_c/(r_c − 1)``; the static stroke is then
    ``S·r_c·(r_s − 1)/(r_s·(r_c − 1))``.

    Returns
    -------
    dict
        ``piston_area`` [m²], ``gas_pressure`` (p0), ``gas_volume`` (V0) [m³], ``static_stroke`` [m],
        ``static_pressure``, ``compressed_pressure`` [Pa].
    """
    T = targets
    area = strut_static_load / (T.static_pressure - ATMOSPHERIC_PRESSURE)
    rs, rc = T.static_ratio, T.compressed_ratio
    return {"piston_area": area, "gas_pressure": T.static_pressure / rs,
            "gas_volume": area * stroke * rc / (rc - 1.0), "static_stroke": stroke * rc * (rs - 1.0) / (rs * (rc - 1.0)),
            "static_pressure": T.static_pressure, "compressed_pressure": T.static_pressure * rc / rs}


def ideal_drop(dropped_mass: float, unsprung_mass: float, tyre_stiffness: float, tyre_damping: float,
               load: float, sink_speed: float, dt: float = 1e-5) -> dict[str, np.ndarray]:
    """The closure-rate history of an ideal strut whose force is ``load`` [N] whenever it strokes.

    A drop with lift equal to the weight (the drop test's): the sprung mass
    ``M = dropped_mass − unsprung_mass`` falls at ``sink_speed`` on a wheel whose tyre
    pushes ``k_t·δ + c_t·δ̇``; the strut stays locked until the force that holds the two
    masses together would exceed ``load``, then strokes at exactly ``load`` until the
    sprung mass stops, the wheel held on its tyre at that load. Semi-implicit Euler at
    ``dt`` [s]. The strut force is ``load`` over the whole stroke: the flat-topped
    load–stroke curve of efficiency 1. The rate is the mean over 40 equal bins of the
    stroke used.

    Returns
    -------
    dict
        ``stroke`` (the bins' centres) and ``rate`` [m], [m/s]; ``stroke_used`` [m].
    """
    big, m = dropped_mass - unsprung_mass, unsprung_mass
    v = sink_speed  # positive down, as z
    delta = s = t = 0.0
    # locked: body and wheel fall together on the tyre until the strut's share of the tyre force exceeds the load
    # (the lift, equal to the dropped weight, acts on the sprung mass: big·a_s = −m·g − F_s, m·a_u = m·g + F_s − F_t)
    while big * max(tyre_stiffness * delta + tyre_damping * v, 0.0) / (big + m) - m * GRAVITY <= load:
        ft = max(tyre_stiffness * delta + tyre_damping * v, 0.0)
        v -= ft / (big + m) * dt
        delta += v * dt
        t += dt
        if v <= 0.0 or t > 5.0:
            raise SizingError(f"the tyre alone stops the drop below the design load {load:.4g} N: no stroke needed")
    strokes, times = [0.0], [t]
    # stroking: the body decelerates at (m·g + load)/big; the wheel stays on its tyre at that load (its
    # ringing, a few centimetres per second about rest, averaged out), so the closure rate is the body's speed
    while v > 0.0:
        v -= (m * GRAVITY + load) / big * dt
        s += max(v, 0.0) * dt
        t += dt
        strokes.append(s)
        times.append(t)
    stroke, time = np.array(strokes), np.array(times)
    bins = np.linspace(0.0, stroke[-1], 41)
    at = np.interp(bins, stroke, time)
    rate = np.diff(bins) / np.maximum(np.diff(at), 1e-12)
    return {"stroke": 0.5 * (bins[1:] + bins[:-1]), "rate": rate, "stroke_used": float(bins[-1])}


def metering_pin(stroke: np.ndarray, rate: np.ndarray, load: float, strut: dict, targets: GearSizingTargets,
                 stations: int = PIN_STATIONS, smallest: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """Orifice area against stroke that holds the strut force at ``load`` along a closure-rate history.

    Along the history the orifice must carry what the gas (polytropic, ``impact_index``)
    and the seal friction leave of ``load``: ``F_o(s) = load − F_gas(s) − μ·F_gas(s)``,
    and ``F_o = ρ·Ah³·ṡ²/(2·(Cd·A)²)`` gives ``A(s)``. Sampled at ``stations`` strokes
    from 0 to the strut's full stroke; past the history's last stroke the pin keeps its
    last area. Where the gas alone reaches ``load`` the pin cannot help: ValueError.

    Parameters
    ----------
    stroke, rate : ndarray
        The closure-rate history [m], [m/s] (:func:`ideal_drop`).
    load : float
        [N].
    strut : dict
        ``piston_area``, ``gas_pressure``, ``gas_volume``, ``stroke`` (full) of the strut (SI).

    Returns
    -------
    pin_stroke, pin_area : ndarray, shape (stations,)
    """
    T = targets
    gas = on_arrays(gas_force)(stroke, strut["piston_area"], strut["gas_pressure"], strut["gas_volume"],
                               T.impact_index, ATMOSPHERIC_PRESSURE)
    orifice = load - gas * (1.0 + T.friction)
    if np.any(orifice <= 0.0):
        raise ValueError(f"the gas spring alone reaches the design load at {stroke[np.argmax(orifice <= 0)]:.3f} m")
    with np.errstate(divide="ignore"):
        area = np.where(rate > 0, orifice_area_for(orifice / np.maximum(rate, 1e-12) ** 2, T.oil_density,
                                                   strut["piston_area"], T.discharge_coefficient), 0.0)
    stations_at = np.linspace(0.0, strut["stroke"], stations)
    # the smallest area is a fraction ``smallest`` of the largest: a pin never closes the orifice
    area = np.maximum(area, smallest * area.max())
    return stations_at, np.interp(stations_at, stroke, area, right=area[-1])


def closure_history(result, bins: int = 40) -> dict[str, np.ndarray]:
    """The closure-rate history of a simulated drop's first compression: mean rate over ``bins`` equal bins of stroke.

    Parameters
    ----------
    result : DropTestResult

    Returns
    -------
    dict
        ``stroke`` (the bins' centres) [m], ``rate`` [m/s], ``stroke_used`` [m].
    """
    from activegear.certify.cases import first_maximum

    t, s = result.response.t, result.response.channel("suspension_travel_nose")[0]
    k = first_maximum(s)
    s, t = np.maximum.accumulate(s[:k + 1]), t[:k + 1]
    rising = np.r_[True, np.diff(s) > 0.0]
    s, t = s[rising], t[rising]
    edges = np.linspace(0.0, s[-1], bins + 1)
    at = np.interp(edges, s, t)
    rate = np.diff(edges) / np.maximum(np.diff(at), 1e-12)
    return {"stroke": 0.5 * (edges[1:] + edges[:-1]), "rate": rate, "stroke_used": float(s[-1])}


def _with_pin(strut: GearDesign, pin: tuple) -> GearDesign:
    """``strut`` with the metering pin ``(stroke, area)`` as its design file states it (four significant digits)."""
    return replace(strut, oleo=replace(strut.oleo, metering_pin=MeteringPin(
        stroke=tuple(_four(x) for x in pin[0]), area=tuple(_four(a) for a in pin[1]))))


@dataclass
class PinTuning:
    """A metering pin tuned on the simulated 10 ft/s drop by :func:`tune_pin` (SI units).

    Attributes
    ----------
    pin : tuple of ndarray or None
        ``(stroke, area)`` [m], [m²] of the most efficient pin that holds, as its design file states it;
        None if none does.
    limit, reserve : DropTestResult or None
        Its 10 ft/s and 12 ft/s drops.
    history : list of dict
        Each target load: ``load`` [N], and after its last pass ``strut_force_peak``, ``reaction_peak`` [N],
        ``efficiency`` [1], ``stroke_max`` [m].
    """

    pin: tuple | None
    limit: object
    reserve: object
    history: list


def tune_pin(aircraft: Aircraft, strut: GearDesign, gear: str, allowed: float, targets: GearSizingTargets, *,
             start=None, loads: int = PIN_LOADS, passes: int = PIN_PASSES, lowest: float = PIN_LOWEST,
             smallest: float = PIN_SMALLEST) -> PinTuning:
    """A metering pin for ``strut`` whose simulated 10 ft/s drop stays within ``allowed`` [N] at the best efficiency.

    The pin starts from the closure-rate history of ``start`` (the drop of the strut as it is,
    :func:`closure_history`, :func:`metering_pin` at ``allowed``). Then, for target loads from
    ``allowed`` down to ``lowest·allowed`` (``loads`` of them), ``passes`` times: drop the strut
    with the pin, and at each station the drop strokes past scale the pin's area by
    ``√(F_o/F_o*)``, the orifice force the drop had (strut force less gas and friction) over
    the one the target leaves, so that the force flattens at the target (before the force first
    reaches the target, where the tyre is still loading, an area is only widened: narrowing it
    there stiffens the strut at touchdown and raises the ground reaction). The ground reaction
    runs above the strut force by the wheel's inertia and the strut's force is not flat where
    the tyre is still loading, so the target must lie below ``allowed``: of all the pins
    tried, the most efficient whose 10 ft/s peak strut force and ground reaction stay within
    ``allowed`` without bottoming and whose 12 ft/s reserve drop keeps ``stroke_margin`` of
    the stroke, is kept. The smallest area is ``smallest`` of the largest (:data:`PIN_SMALLEST`), and after
    each correction every station is raised to the widest area after it: a real pin's area falls
    monotonically along the stroke (the pin thickens as the strut closes), and the projection only
    widens, which never stiffens the strut.

    Returns
    -------
    PinTuning
    """
    from activegear.certify.cases import first_maximum

    T, o = targets, strut.oleo
    if start is None:
        start = _drop(aircraft, strut, gear, REPORT_SPEEDS["10 ft/s"])
    gas = {"piston_area": o.piston_area, "gas_pressure": o.gas_pressure, "gas_volume": o.gas_volume,
           "stroke": strut.stroke}
    history, candidates = [], []
    if start is None:
        return PinTuning(None, None, None, history)
    h = closure_history(start)
    try:
        pin = metering_pin(h["stroke"], h["rate"], allowed, gas, T, smallest=smallest)
    except ValueError:  # the gas alone reaches the load within the drop's stroke: no pin can flatten it
        return PinTuning(None, None, None, history)
    pin = (pin[0], _monotone(pin[1], smallest))
    # what the gas and the seal carry at each station: the rest of the strut force is the orifice's
    gas_seal = on_arrays(gas_force)(pin[0], o.piston_area, o.gas_pressure, o.gas_volume, T.impact_index,
                                    ATMOSPHERIC_PRESSURE) * (1.0 + T.friction)
    for load in allowed * np.linspace(1.0, lowest, loads):
        entry = {"load": float(load)}
        history.append(entry)
        for _ in range(passes):
            pin = (pin[0], np.array([_four(a) for a in pin[1]]))
            r = _drop(aircraft, _with_pin(strut, pin), gear, REPORT_SPEEDS["10 ft/s"])
            if r is None:
                break
            entry.update(strut_force_peak=r.strut_force_peak, reaction_peak=r.reaction_peak,
                         efficiency=r.efficiency, stroke_max=r.stroke_max)
            if max(r.strut_force_peak, r.reaction_peak) <= allowed and not r.bottomed:
                candidates.append((r.efficiency, pin, r))
            s, f = (r.response.channel(c)[0] for c in ("suspension_travel_nose", "suspension_force_nose"))
            k = first_maximum(s)
            s, f = np.maximum.accumulate(s[:k + 1]), f[:k + 1]
            rising = np.r_[True, np.diff(s) > 0.0]
            s, f = s[rising], f[rising]
            had, wanted = np.interp(pin[0], s, f) - gas_seal, load - gas_seal
            ok = (pin[0] > 0.0) & (pin[0] < s[-1]) & (wanted > 0.0) & (had > 0.0)
            ratio = np.where(ok, np.clip(had / np.where(ok, wanted, 1.0), 0.5, 2.0), 1.0)
            # before the force first reaches the target the tyre is still loading: widen there, never narrow
            reached = s[np.argmax(f >= load)] if np.any(f >= load) else s[-1]
            ratio = np.where(pin[0] < reached, np.maximum(ratio, 1.0), ratio)
            pin = (pin[0], _monotone(pin[1] * np.sqrt(ratio), smallest))
    for _, pin, limit in sorted(candidates, key=lambda c: -c[0]):
        reserve = _drop(aircraft, _with_pin(strut, pin), gear, REPORT_SPEEDS["12 ft/s"], case="reserve")
        if (reserve is not None and not reserve.bottomed and reserve.passed is not False
                and reserve.stroke_max <= (1.0 - T.stroke_margin) * strut.stroke):
            return PinTuning(pin, limit, reserve, history)
    return PinTuning(None, None, None, history)


def _monotone(area: np.ndarray, smallest: float) -> np.ndarray:
    """``area`` made to fall along the stroke as a real pin's does (each station raised to the widest after it:
    widening never stiffens the strut), its smallest ``smallest`` of its largest."""
    area = np.maximum.accumulate(area[::-1])[::-1]
    return np.maximum(area, smallest * area.max())


def gear_design_load(aircraft: Aircraft, gear: str, targets: GearSizingTargets = GearSizingTargets()) -> float:
    """The load ``gear``'s 10 ft/s drop may not exceed [N] (step 1 of :func:`size_oleo_gear`).

    The aircraft's ``[limits] limit_load`` of the gear or, if less, what its limit load factor allows the
    drop, ``(n_limit − 1)·W`` (the drop's load factor is ``1 + reaction/W`` with lift equal to weight);
    without ``[limits]``, ``targets.load_factor·W``.
    """
    from activegear.certify.droptest import GEARS, drop_weight

    weight, limits = drop_weight(aircraft, gear), aircraft.limits
    if limits is None:
        return targets.load_factor * weight
    return min(limits.limit_load.as_tuple()[GEARS[gear]], (limits.limit_load_factor - 1.0) * weight)


def _strut(gas: dict, stroke: float, orifice: float, pin: tuple | None, targets: GearSizingTargets) -> GearDesign:
    """The strut as its design file states it (four significant digits), so that what is simulated is what is written."""
    T = targets
    gas = {k: _four(v) for k, v in gas.items()}
    stroke, orifice = _four(stroke), _four(orifice)
    oleo = OleoStrut(
        piston_area=gas["piston_area"], gas_pressure=gas["gas_pressure"], gas_volume=gas["gas_volume"],
        hydraulic_area=gas["piston_area"], orifice_area=orifice,
        rebound_orifice_area=_four(orifice / math.sqrt(T.rebound_factor)), polytropic_index=T.impact_index,
        discharge_coefficient=T.discharge_coefficient, oil_density=T.oil_density, friction=T.friction,
        friction_velocity=T.friction_velocity)
    return GearDesign(type="oleo", stroke=stroke, oleo=oleo)


def _four(x: float) -> float:
    return float(f"{x:.4g}")


def _drop(aircraft, strut, gear, speed, case="limit"):
    """The drop test of ``strut``; None where the simulator cannot run it (a strut too stiff for its step)."""
    from activegear.certify.droptest import drop_test
    from activegear.errors import SimulationError

    design = Design(name="sizing", nose=strut, main=strut)
    try:
        return drop_test(aircraft, design, gear, sink_speed=speed, case=case, duration=1.5)
    except SimulationError:
        return None


def size_oleo_gear(aircraft: Aircraft, gear: str = "main", targets: GearSizingTargets = GearSizingTargets(), *,
                   iterations: int = 30, areas: int = 14, pin_loads: int = PIN_LOADS,
                   pin_passes: int = PIN_PASSES, design_load: float | None = None) -> OleoGearSizing:
    """Size a passive oleo-pneumatic strut for ``gear`` of ``aircraft`` on its simulated drop tests.

    1. **Loads.** ``W`` is the former §25.725(b) drop weight
       (:func:`~activegear.certify.droptest.drop_weight`); the strut carries ``W`` less
       its wheel's weight. The design load is the aircraft's ``[limits] limit_load``
       of the gear or, if less, what its limit load factor allows the drop
       (``(n_limit − 1)·W``, lift equal to weight); without ``[limits]``, ``N·W``.
    2. **Stroke**, first from the energy of the 10 ft/s drop absorbed at the target
       efficiency and the design load, less the tyre's share, then lengthened by 4 %
       at a time until the 12 ft/s reserve drop leaves ``stroke_margin`` of it unused
       without bottoming (the least such stroke, within 4 %).
    3. **Gas** from the pressure ratios on the isothermal curve (:func:`gas_spring`):
       static equilibrium isothermal, the impact polytropic (``impact_index``, Currey
       ch. 5).
    4. **Constant orifice**: of ``areas`` orifice areas about the one that carries the
       design load at the ideal flat-topped drop's largest closure rate (:func:`ideal_drop`),
       the one with the highest 10 ft/s efficiency whose peak strut force and ground
       reaction stay within ``(1 − load_margin)`` of the design load. The rebound orifice
       gives ``rebound_factor`` times the damping.
    5. **Metering pin** tuned on the simulated 10 ft/s drop (:func:`tune_pin`: from its
       closure-rate history, then flattened at ``pin_loads`` target loads, ``pin_passes``
       drops each, its area falling along the stroke as a real pin's); the strut keeps it where it holds the design load and the reserve drop
       and beats the constant orifice's efficiency. The ideal drop's pin
       (:func:`metering_pin`) is reported beside it.

    Parameters
    ----------
    aircraft : Aircraft
        Needs ``landing_mass`` (and ``cg_height`` for the nose gear).
    gear : {"nose", "main"}
    targets : GearSizingTargets, optional
    iterations : int, optional
        Most stroke iterations.
    areas : int, optional
        Constant orifice areas tried per stroke.
    pin_loads, pin_passes : int, optional
        Target loads the metering pin is tuned at, and drops at each (:func:`tune_pin`).
    design_load : float, optional
        The design load [N] in place of step 1's (:func:`gear_design_load`): lowered by
        :func:`~activegear.certify.design_sizing.size_oleo_design` where a landing case needs it.

    Returns
    -------
    OleoGearSizing
        Its ``checks`` say which targets hold; ``holds`` that all do.

    Raises
    ------
    ConfigError
        For a bad gear or an aircraft the drop test refuses.
    """
    from activegear.certify.droptest import GEARS, drop_weight

    T = targets
    weight = drop_weight(aircraft, gear)
    i = GEARS[gear]
    m, kt, ct = (t.as_tuple()[i] for t in (aircraft.unsprung_mass, aircraft.tyre_stiffness, aircraft.tyre_damping))
    static = weight - m * GRAVITY
    if design_load is None:
        design_load = gear_design_load(aircraft, gear, T)
    allowed = (1.0 - T.load_margin) * design_load
    v_limit, v_reserve = REPORT_SPEEDS["10 ft/s"], REPORT_SPEEDS["12 ft/s"]
    # the least stroke the 10 ft/s drop's energy needs at the target efficiency, less the tyre's share: too short
    # for the reserve drop, and lengthened until that holds
    energy = 0.5 * weight / GRAVITY * v_limit ** 2 - 0.5 * design_load ** 2 / kt
    stroke = energy / (T.efficiency * design_load)
    ideal = ideal_drop(weight / GRAVITY, m, kt, ct, allowed, v_limit)
    history, held = [], []
    for _ in range(iterations):
        gas = gas_spring(static, stroke, T)
        try:
            pin = metering_pin(ideal["stroke"], ideal["rate"], allowed, {**gas, "stroke": stroke}, T)
        except ValueError:  # the gas is too stiff for a flat top: a longer stroke softens it
            stroke *= 1.04
            continue
        centre = float(orifice_area_for(allowed / ideal["rate"].max() ** 2, T.oil_density, gas["piston_area"],
                                        T.discharge_coefficient))
        best = None
        for area in centre * np.geomspace(0.5, 2.5, areas):
            r = _drop(aircraft, _strut(gas, stroke, float(area), pin, T), gear, v_limit)
            fits = r is not None and max(r.strut_force_peak, r.reaction_peak) <= allowed and not r.bottomed
            if fits and (best is None or r.efficiency > best[1].efficiency):
                best = (float(area), r)
        entry = {"stroke": _four(stroke), "orifice_area": math.nan, "strut_force_peak": math.nan,
                 "efficiency": math.nan, "reserve_stroke": math.nan, "reserve_bottomed": True}
        history.append(entry)
        if best is not None:
            area, limit = best
            strut = _strut(gas, stroke, area, pin, T)
            reserve = _drop(aircraft, strut, gear, v_reserve, case="reserve")
            if reserve is None:
                stroke *= 1.04
                continue
            entry.update(orifice_area=_four(area), strut_force_peak=limit.strut_force_peak,
                         efficiency=limit.efficiency, reserve_stroke=reserve.stroke_max,
                         reserve_bottomed=reserve.bottomed)
            if not reserve.bottomed and reserve.stroke_max <= (1.0 - T.stroke_margin) * strut.stroke:
                held.append((limit.efficiency, strut, pin, gas))
                if limit.efficiency >= T.efficiency:
                    break
        stroke *= 1.04  # a longer stroke: a softer gas spring, a flatter load-stroke curve
    if not held:
        raise SizingError(f"no {gear} strut found in {iterations} iterations (last stroke {stroke:.3f} m)")
    # the first that reaches the target efficiency, or the most efficient of those that hold their loads
    _, strut, pin, gas = held[-1] if held[-1][0] >= T.efficiency else max(held, key=lambda h: h[0])
    # the metering pin tuned on the simulated drops, kept where it holds the loads and the reserve and beats the
    # constant orifice
    constant = _drop(aircraft, strut, gear, v_limit)
    tuned = tune_pin(aircraft, strut, gear, allowed, T, start=constant, loads=pin_loads, passes=pin_passes)
    pin_used = False
    if tuned.pin is not None and tuned.limit.efficiency > constant.efficiency:
        strut, pin_used = _with_pin(strut, tuned.pin), True
    drops = {label: _drop(aircraft, strut, gear, v, case="reserve" if v == v_reserve else "limit")
             for label, v in REPORT_SPEEDS.items()}
    limit, reserve = drops["10 ft/s"], drops["12 ft/s"]
    checks = {
        "design_load": max(limit.strut_force_peak, limit.reaction_peak) <= design_load,
        "reserve": (not reserve.bottomed) and reserve.stroke_max <= (1.0 - T.stroke_margin) * stroke,
        "efficiency": limit.efficiency >= T.efficiency,
    }
    used = ideal["stroke_used"]
    ideal_out = {**ideal, "efficiency": 1.0, "load": allowed, "stroke_used": used, "pin_stroke": pin[0],
                 "pin_area": pin[1]}
    if pin_used:
        pin = (np.asarray(strut.oleo.metering_pin.stroke), np.asarray(strut.oleo.metering_pin.area))
    return OleoGearSizing(
        gear=gear, strut=strut, design_load=design_load, drop_weight=weight, strut_static_load=static,
        static_stroke=gas["static_stroke"], static_pressure=gas["static_pressure"],
        extended_pressure=gas["gas_pressure"], compressed_pressure=gas["compressed_pressure"],
        pin_stroke=pin[0], pin_area=pin[1], ideal=ideal_out, drops=drops, history=history, checks=checks, targets=T,
        pin_used=pin_used, pin_history=tuned.history, constant_orifice=constant)
