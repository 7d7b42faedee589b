"""The measures an engineer sizes a gear by, from a simulation's accumulated channels and events.

Every measure exists for both models. In the paper's model the tyres are
bilateral springs that may pull: there "touchdown" is the first sample at which a
tyre pushes, "airborne" the time after it with no tyre pushing (the time the
aircraft would have left the runway), and ``tyre_force_min`` goes negative where a
tyre pulls. Per-gear measures have one value per gear (nose, left, right).

=========================  ====  ======  =====================================================================
key                        gear  unit    meaning
=========================  ====  ======  =====================================================================
load_factor_peak           no    1       largest ``n = 1 − z̈/g`` at the centre of gravity
strut_force_peak           yes   N       largest strut force (compression positive, actuator included)
tyre_force_peak            yes   N       largest tyre force
tyre_force_min             yes   N       smallest tyre force (negative: the paper's tyre pulls)
stroke_max                 yes   m       largest strut travel
efficiency                 yes   1       shock-absorber efficiency over the first compression stroke (from
                                         the gear's touchdown to the first maximum of its stroke: once 5 mm
                                         are used, a drop of 1 mm or 2 % of the stroke used marks it),
                                         ``∫ Fs ds / (max Fs · (max s − s_touchdown))``, the force integrated
                                         over the growth of the stroke only: at most 1; NaN if the gear never
                                         touched
bottomed                   yes   bool    the strut passed its stroke
airborne_time              no    s       time after the first touchdown with no tyre pushing on the runway
wk_rms_acceleration        no    m/s²    ISO 2631-1 W_k weighted RMS acceleration ``a_w`` (at the seat) over
                                         the 4 s from the first touchdown (``layout.AW_WINDOW``; to the end
                                         of the record if it is shorter)
mtvv                       no    m/s²    maximum transient vibration value: the largest running RMS of the
                                         weighted acceleration, integration time 1 s (ISO 2631-1 §6.3.1,
                                         exponential form, Eq. 3)
vdv                        no    m/s^1.75  vibration dose value ``(∫ a_w⁴ dt)^¼`` over the record
energy_balance_error       no    1       largest energy-balance residual over the landing, relative to the
                                         initial kinetic energy plus the largest change of potential energy
actuator_power_peak        yes   W       largest hydraulic power ``|Q|·(psh − psl)``
actuator_energy            yes   J       hydraulic energy ``∫ |Q|·(psh − psl) dt``
=========================  ====  ======  =====================================================================

With a forward speed (the physical model's rolling wheels, SPEC §8) four more, per gear:

=========================  ====  ======  =====================================================================
drag_force_peak            yes   N       largest drag load at the ground, aft: the spin-up's
spring_back_peak           yes   N       largest forward load at the ground: the spring-back's (0: none)
spin_up_time               yes   s       from the tyre's touchdown to its wheel's spin-up, when the drag first
                                         falls through zero (inf: not within the record)
side_force_peak            yes   N       largest side load at the ground, either way (drift, crab, roll rate)
=========================  ====  ======  =====================================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from activegear.signals import layout as L

GEAR_NAMES = ("nose", "left", "right")


@dataclass(frozen=True)
class EngineeringMeasure:
    """One engineering measure: its key, unit, whether it has a value per gear, and its meaning.

    ``bound_row`` and ``bound_kind`` name the accumulated kernel measure that bounds it
    from below while the landing runs (the maximum or the RMS of a channel row), or
    None when it has no such bound (its value then counts as 0 in a partial cost, which
    is exact only if it cannot be negative: ``nonnegative``).
    """

    key: str
    unit: str
    per_gear: bool
    doc: str
    bound_kind: str | None = None
    bound_row: int | None = None
    nonnegative: bool = True
    #: an extreme of a channel the simulator accumulates at engineering="peaks" (no events, filter or energies)
    peak: bool = False
    #: what a table shows beside the key where the key alone does not say it (a window, a standard's name)
    note: str = ""


MEASURES = {m.key: m for m in (
    EngineeringMeasure("load_factor_peak", "1", False, "Peak load factor at the centre of gravity", "max", L.C_N,
                       peak=True),
    EngineeringMeasure("strut_force_peak", "N", True, "Peak strut force", "max", L.C_FS, peak=True),
    EngineeringMeasure("tyre_force_peak", "N", True, "Peak tyre force", "max", L.C_FT, peak=True),
    EngineeringMeasure("tyre_force_min", "N", True, "Smallest tyre force", nonnegative=False, peak=True),
    EngineeringMeasure("stroke_max", "m", True, "Largest stroke", "max", L.C_RD, peak=True),
    EngineeringMeasure("efficiency", "1", True, "Shock-absorber efficiency"),
    EngineeringMeasure("bottomed", "", True, "Bottomed"),
    EngineeringMeasure("airborne_time", "s", False, "Time airborne after touchdown"),
    EngineeringMeasure("wk_rms_acceleration", "m/s²", False, "W_k weighted RMS acceleration a_w",
                       note=f"a_w, {L.AW_WINDOW:g} s from touchdown"),
    EngineeringMeasure("mtvv", "m/s²", False, "Maximum transient vibration value MTVV",
                       note=f"largest {L.MTVV_TIME:g} s running RMS of a_w"),
    EngineeringMeasure("vdv", "m/s^1.75", False, "Vibration dose value VDV", note="whole record"),
    EngineeringMeasure("energy_balance_error", "1", False, "Energy balance error"),
    EngineeringMeasure("actuator_power_peak", "W", True, "Peak hydraulic power", "max", L.C_POWER),
    EngineeringMeasure("actuator_energy", "J", True, "Hydraulic energy", "max", L.C_EHYD),
)}
#: the measures of a landing with a forward speed (SPEC §8), beside those of every landing
ROLLING_MEASURES = {m.key: m for m in (
    EngineeringMeasure("drag_force_peak", "N", True, "Peak spin-up drag (aft)", "max", L.C_DRAG),
    EngineeringMeasure("spring_back_peak", "N", True, "Peak spring-back load (forward)"),
    EngineeringMeasure("spin_up_time", "s", True, "Spin-up time"),
    EngineeringMeasure("side_force_peak", "N", True, "Peak side load (either way)"),
)}


def engineering_measures(resp) -> dict[str, np.ndarray]:
    """Every engineering measure of a response: shape (n,) or, per gear, (n, 3).

    ``resp`` must have been simulated with ``engineering=True`` (with ``"peaks"``,
    only the measures marked ``peak`` are there). A design that failed gets NaN
    (``bottomed``: False).
    """
    if resp.raw_max is None:
        raise ValueError("no engineering measures: simulate(..., engineering=True)")
    vmax, vmin, ev = resp.raw_max, resp.raw_min, resp.events
    if ev is None:
        return _masked(resp, {
            "load_factor_peak": vmax[:, L.C_N], "strut_force_peak": vmax[:, L.C_FS + np.arange(3)],
            "tyre_force_peak": vmax[:, L.C_FT + np.arange(3)], "tyre_force_min": vmin[:, L.C_FT + np.arange(3)],
            "stroke_max": vmax[:, L.C_RD + np.arange(3)]})

    def per_gear(row):
        return row + np.arange(3)

    model = resp.model
    touched = ev[:, L.X_PHASE + np.arange(3)] > 0
    with np.errstate(all="ignore"):  # a failed design's values are replaced below
        kinetic0 = 0.5 * (model.mass * model.y0[:, 6:] ** 2).sum(axis=1)
        potential0 = model.energy0 - kinetic0
        change = np.maximum(np.abs(vmax[:, L.C_EPOT] - potential0), np.abs(vmin[:, L.C_EPOT] - potential0))
        residual = np.maximum(np.abs(vmax[:, L.C_ERESID]), np.abs(vmin[:, L.C_ERESID]))
        fmax = ev[:, L.X_FMAX + np.arange(3)]
        used = ev[:, L.X_SMAX + np.arange(3)] - ev[:, L.X_STROKE0 + np.arange(3)]
        # undefined until the strut has compressed under load
        efficiency = np.where((fmax > 0) & (used > 0), ev[:, L.X_WORK + np.arange(3)] / (fmax * used), np.nan)
        window = ev[:, L.X_AW_N]
        aw = np.sqrt(ev[:, L.X_AW_SUM] / np.maximum(window, 1.0))  # 0 if no tyre ever touched
        scale = kinetic0 + change
        balance = np.where(residual == 0.0, 0.0, residual / np.where(scale > 0, scale, np.nan))
    dt = 1.0 / resp.sample_rate
    values = {
        "load_factor_peak": vmax[:, L.C_N],
        "strut_force_peak": vmax[:, per_gear(L.C_FS)],
        "tyre_force_peak": vmax[:, per_gear(L.C_FT)],
        "tyre_force_min": vmin[:, per_gear(L.C_FT)],
        "stroke_max": vmax[:, per_gear(L.C_RD)],
        "efficiency": np.where(touched, efficiency, np.nan),
        "bottomed": np.isfinite(ev[:, L.X_BOTTOM + np.arange(3)]),
        "airborne_time": ev[:, L.X_AIRBORNE],
        "wk_rms_acceleration": aw,
        "mtvv": np.sqrt(ev[:, L.X_MS_MAX]),
        "vdv": (resp.raw_sumsq[:, L.C_AW2] * dt) ** 0.25,
        "energy_balance_error": balance,
        "actuator_power_peak": vmax[:, per_gear(L.C_POWER)],
        "actuator_energy": vmax[:, per_gear(L.C_EHYD)],
    }
    if model.rolling:
        values.update(drag_force_peak=vmax[:, per_gear(L.C_DRAG)],
                      spring_back_peak=np.maximum(-vmin[:, per_gear(L.C_DRAG)], 0.0),
                      spin_up_time=ev[:, L.X_SPUN + np.arange(3)] - ev[:, L.X_TOUCHDOWN + np.arange(3)],
                      side_force_peak=np.maximum(vmax[:, per_gear(L.C_SIDE)], -vmin[:, per_gear(L.C_SIDE)]))
    return _masked(resp, values)


def _masked(resp, values: dict) -> dict:
    ok = resp.success
    for key, value in values.items():
        mask = ok if value.ndim == 1 else ok[:, None]
        values[key] = np.where(mask, value, False if value.dtype == bool else np.nan)
    return values


def event_times(resp) -> dict[str, np.ndarray]:
    """Per gear (n, 3): the first time each tyre pushed and each strut passed its stroke [s]; inf: never."""
    ev = resp.events
    return {"touchdown_time": ev[:, L.X_TOUCHDOWN + np.arange(3)], "bottoming_time": ev[:, L.X_BOTTOM + np.arange(3)]}
