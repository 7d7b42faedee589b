"""Validated configuration objects: aircraft, design and scenario.

All values are SI inside (m, kg, s, N, Pa, rad). Angles are given in degrees only
in scenario files and flags (``pitch_deg``, ``roll_deg``) and are converted here.

Each object is a frozen dataclass whose fields carry a unit and a rule in their
metadata; :func:`build` turns a TOML table into an object and reports *every*
violation at once, naming the field path, the value with its unit and the rule,
e.g. ``aircraft.sprung_mass = -1 kg: must be > 0``.
"""

from __future__ import annotations

import math
import re
import reprlib
import unicodedata
from dataclasses import MISSING as _MISSING
from dataclasses import dataclass, field, fields, make_dataclass, replace
from typing import Any, ClassVar

from activegear.constants import ATMOSPHERIC_PRESSURE
from activegear.errors import ConfigError, Violation

GEARS = ("nose", "left", "right")


def _model(column: str | None = None, fill: float = 0.0, feeds: tuple[str, ...] = (), applies: str | None = None,
           use: str | None = None, default_from: str | None = None) -> dict:
    """Where a parameter goes in the model and the kernel: the metadata :mod:`activegear.config.parameters` reads.

    ``column``: copied as it is into the model quantity and kernel column of that name
    (``TouchdownModel.columns``, ``sim/_columns``), ``fill`` where it does not apply (a
    gear without the table, an unset value, or outside ``applies``: ``"oleo"``,
    ``"active"``, ``"physical"``). ``feeds``: the model quantities computed from it.
    ``use``: what reads it beside the model (``"certify"``, ``"grid"``, ``"response"``). ``default_from``:
    the field whose value an unset one takes.
    """
    meta = {"fill": fill, "feeds": tuple(feeds), "applies": applies, "use": use, "default_from": default_from}
    if column is not None:
        meta["column"] = column
    return meta


def _f(unit: str, rule: str = "finite", doc: str = "", default: Any = None, *, model: dict | None = None,
       **limits: float):
    """Dataclass field with unit, rule, description and place in the model (``model=_model(...)``) in its metadata.

    ``limits`` are bounds a field has beyond its rule, checked with the rules between
    fields (after every field passed its own): ``at_most`` (the value must not exceed
    it) and ``exceeds`` (the value must be above it).
    """
    meta = {"unit": unit, "rule": rule, "doc": doc, **(model or {}), **limits}
    if default is None:
        return field(metadata=meta)
    return field(default=default, metadata=meta)


def number_text(value: float) -> str:
    """A number as the messages and docs write it: ``0.001``, ``1.4``, ``600``, ``101325``, ``1e6``, ``1e15``."""
    if value != 0 and math.isfinite(value) and abs(value) >= 1e4:
        mantissa, exponent = f"{value:e}".split("e")
        mantissa = mantissa.rstrip("0").rstrip(".")
        if len(mantissa.lstrip("-")) <= 3:  # 1e6, 2.5e5; not 1.01325e5
            return f"{mantissa}e{int(exponent)}"
    return f"{value:g}"


@dataclass(frozen=True)
class Range:
    """The values a rule accepts: an interval, declared once for validation and documentation.

    ``note`` follows the interval in the message (a unit, a hint). ``inf_ok``: positive
    infinity is accepted too (a limit that may be absent).
    """

    low: float = -math.inf
    high: float = math.inf
    low_open: bool = True
    high_open: bool = True
    inf_ok: bool = False
    note: str = ""

    def contains(self, value: float) -> bool:
        if value == math.inf and self.inf_ok:
            return True
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below and math.isfinite(value)

    @property
    def interval(self) -> str:
        """The accepted values in interval notation: ``(0, 1]``, ``> 0``, ``finite``."""
        low, high = math.isfinite(self.low), math.isfinite(self.high)
        if low and high:
            return (f"{'(' if self.low_open else '['}{number_text(self.low)}, "
                    f"{number_text(self.high)}{')' if self.high_open else ']'}")
        if low:
            return f"{'>' if self.low_open else '>='} {number_text(self.low)}"
        if high:
            return f"{'<' if self.high_open else '<='} {number_text(self.high)}"
        return "finite"

    @property
    def message(self) -> str:
        """What a refused value is told, e.g. ``must be in (0, 1e9] (1 GPa)``."""
        interval = self.interval
        if interval == "finite":
            return "must be finite" + self.note
        if interval[0] in "([":
            return f"must be in {interval}{self.note}"
        return f"must be {interval}{self.note}"


#: every rule a numeric field may name in its metadata, by name
RULES: dict[str, Range] = {
    "finite": Range(),
    "positive": Range(0.0),
    "nonnegative": Range(0.0, low_open=False),
    "fraction": Range(0.0, 1.0, high_open=False),
    "angle": Range(-90.0, 90.0, note=" deg"),
    "limit": Range(0.0, inf_ok=True, note=" (use inf for no limit)"),
    "polytropic": Range(1.0, 1.4, low_open=False, high_open=False),
    # magnitudes beyond these mean nothing physically and break the arithmetic (docs/configuration.md)
    "gain": Range(0.0, 1e6, low_open=False, high_open=False),
    "pressure": Range(0.0, 1e9, high_open=False, note=" (1 GPa)"),
    "pressure0": Range(0.0, 1e9, low_open=False, high_open=False, note=" (1 GPa)"),
    "port": Range(0.0, 1.0, high_open=False, note=" m (a servo valve's port width)"),
    "density": Range(1.0, 1e5, low_open=False, high_open=False, note=" kg/m³"),
    "coefficient": Range(0.0, 1e15, low_open=False, high_open=False),
    "sink": Range(1e-3, 100.0, low_open=False, high_open=False, note=" m/s"),
    "above_one": Range(1.0),
    "at_least_one": Range(1.0, low_open=False),
}


def accepted_range(f) -> Range:
    """Every value a numeric dataclass field accepts: its rule, narrowed by its ``at_most`` and ``exceeds``."""
    r = RULES[f.metadata.get("rule", "finite")]
    at_most, exceeds = f.metadata.get("at_most"), f.metadata.get("exceeds")
    if at_most is not None and at_most < r.high:
        r = replace(r, high=at_most, high_open=False, inf_ok=False)
    if exceeds is not None and exceeds >= r.low:
        r = replace(r, low=exceeds, low_open=True)
    return replace(r, note="")


def _limit(cls, name: str, key: str) -> float:
    """The ``at_most`` or ``exceeds`` bound that field ``name`` of ``cls`` declares."""
    return cls.__dataclass_fields__[name].metadata[key]


_REPR = reprlib.Repr()  # keyword arguments need Python 3.12
_REPR.maxlevel, _REPR.maxdict, _REPR.maxlist = 2, 4, 4
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = 40, 40, 40
_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]{1,64}$")


def _short(value: Any) -> str:
    """Bounded, one-line repr of a value read from a file (any depth, any size)."""
    try:
        return _REPR.repr(value)
    except (RecursionError, ValueError):
        return f"<{type(value).__name__}>"


def _key(key: Any) -> str:
    """A key as it may be printed: bare keys as they are, others quoted and shortened."""
    return key if isinstance(key, str) and _BARE_KEY.match(key) else _short(key)


def _bad_value(path: str, value: Any, shown: str, expected: str) -> Violation:
    """Field ``path`` holds ``value`` (written ``shown``, with its unit), not what was ``expected``."""
    return Violation(path, value, expected, "{path} = " + shown.replace("{", "{{").replace("}", "}}") + ": {expected}")


def _check_number(path: str, value: Any, unit: str, rule: str, errors: list) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        errors.append(_bad_value(path, value, _short(value), f"must be a number [{unit}], got {type(value).__name__}"))
        return None
    try:
        number = float(value)
    except OverflowError:  # a TOML integer beyond float range
        errors.append(_bad_value(path, value, f"an integer of {value.bit_length()} bits {unit}", "must be finite"))
        return None
    accepted = RULES[rule]
    if math.isnan(number) or (math.isinf(number) and not accepted.inf_ok):
        errors.append(_bad_value(path, number, f"{number} {unit}", "must be finite"))
        return None
    if not accepted.contains(number):
        errors.append(_bad_value(path, number, f"{number:g} {unit}", accepted.message))
        return None
    return number


def build(cls, data: Any, path: str, errors: list[str]):
    """Build dataclass ``cls`` from the mapping ``data``, appending problems to ``errors``.

    Returns the object, or ``None`` when any problem was found.
    """
    if not isinstance(data, dict):
        errors.append(f"{path}: must be a table, got {type(data).__name__}")
        return None
    known = {f.name: f for f in fields(cls)}
    required = cls._required(data)
    for key in data:
        if key not in known:
            errors.append(Violation(f"{path}.{_key(key)}", key, f"unknown key (allowed: {', '.join(known)})",
                                    "{path}: {expected}"))
    values: dict[str, Any] = {}
    n_before = len(errors)
    errors.extend(f"{path}{msg}" for msg in cls._conflicts(data))
    for name, f in known.items():
        sub = f"{path}.{name}"
        meta = f.metadata
        if name not in data or (data[name] is None and meta.get("kind") == "optional_table"):  # None: absent
            if f.default is not _MISSING and name not in required:
                continue
            errors.append(Violation(sub, None, "missing key" + (f" ({required[name]})" if name in required else ""),
                                    "{path}: {expected}"))
            continue
        value = data[name]
        kind = meta.get("kind")
        if kind == "str":
            if not isinstance(value, str):
                errors.append(_bad_value(sub, value, _short(value), "must be a string"))
            elif meta.get("choices") and value not in meta["choices"]:
                errors.append(_bad_value(sub, value, _short(value), f"must be one of {', '.join(meta['choices'])}"))
            elif (problem := _text_problem(value, meta)) is not None:
                errors.append(_bad_value(sub, value, _short(value), problem))
            else:
                values[name] = value
        elif kind == "table":
            obj = build(meta["cls"], value, sub, errors)
            if obj is not None:
                values[name] = obj
        elif kind == "optional_table":
            obj = build(meta["cls"], value, sub, errors)
            if obj is not None:
                values[name] = obj
        elif kind == "array":
            numbers = _check_array(sub, value, meta["unit"], meta["rule"], errors)
            if numbers is not None:
                values[name] = numbers
        else:
            number = _check_number(sub, value, meta["unit"], meta["rule"], errors)
            if number is not None:
                values[name] = number
    if len(errors) > n_before:
        return None
    obj = cls(**values)
    # a violation's path is that of a field of the object; a message that starts with "." names one too
    errors.extend(replace(msg, path=path + msg.path) if isinstance(msg, Violation)
                  else f"{path}{msg}" if msg.startswith(".") else f"{path}: {msg}" for msg in obj._cross_check())
    return obj if len(errors) == n_before else None



#: Longest single-line text (names) and free text (descriptions), in characters.
MAX_NAME_LENGTH = 200
MAX_TEXT_LENGTH = 10_000


def _text_problem(value: str, meta: dict) -> str | None:
    """Why a text value is refused (too long, control characters), or None.

    Names end up in file names, table cells and one-line messages, so they are one
    line of printable text; free text may also hold newlines and tabs.
    """
    multiline = meta.get("multiline", False)
    limit = MAX_TEXT_LENGTH if multiline else MAX_NAME_LENGTH
    if len(value) > limit:
        return f"must be at most {limit} characters, got {len(value)}"
    allowed = "\n\t" if multiline else ""
    for ch in value:
        if ch not in allowed and unicodedata.category(ch) in ("Cc", "Cs"):
            return f"must not contain control characters (found {ch!r})"
    return None


def _str(doc: str, default: Any = _MISSING, choices: tuple[str, ...] = (), multiline: bool = False):
    meta = {"kind": "str", "doc": doc, "choices": choices, "unit": "", "multiline": multiline}
    if default is _MISSING:
        return field(metadata=meta)
    return field(default=default, metadata=meta)


def _table(cls, doc: str, default: Any = _MISSING, unit: str = "", model: dict | None = None):
    """A table field; ``unit`` is that of its fields where they carry none (the per-gear tables).

    ``model`` (:func:`_model`) places a per-gear table's values, or every field below the table.
    """
    meta = {"kind": "table" if default is _MISSING else "optional_table", "cls": cls, "doc": doc, "unit": unit,
            **(model or {})}
    if default is _MISSING:
        return field(metadata=meta)
    return field(default=default, metadata=meta)


def _array(unit: str, rule: str, doc: str):
    """A field holding a list of numbers [``unit``], each passing ``rule`` (the points of a table such as a pin's)."""
    return field(metadata={"kind": "array", "unit": unit, "rule": rule, "doc": doc})


def _check_array(path: str, value: Any, unit: str, rule: str, errors: list) -> tuple[float, ...] | None:
    if not isinstance(value, (list, tuple)):  # a tuple: a loaded design's table, rebuilt with a changed value
        errors.append(_bad_value(path, value, _short(value), f"must be a list of numbers [{unit}]"))
        return None
    n_before = len(errors)
    numbers = tuple(_check_number(f"{path}[{k}]", x, unit, rule, errors) for k, x in enumerate(value))
    return numbers if len(errors) == n_before else None


class _Checked:
    #: the rules between fields that ``_cross_check`` and ``_required`` enforce, in words (docs/configuration.md)
    between_fields: ClassVar[tuple[str, ...]] = ()

    def _cross_check(self) -> list[str]:
        return []

    @classmethod
    def _required(cls, data: dict) -> dict[str, str]:
        """Fields that have a default but are required by the other values given: name -> why."""
        return {}

    @classmethod
    def _conflicts(cls, data: dict) -> list[str]:
        """Keys that must not be given together: messages, each starting with ``.`` and a field's name."""
        return []

    @property
    def derived(self) -> tuple[str, ...]:
        """Fields whose values come from other fields here (a file gives those instead)."""
        return ()


# ----------------------------------------------------------------------------- aircraft
# where the aircraft's parameters go in the model (see _model)
_MASS = _model(feeds=("mass", "loop", "lift_weight", "energy0"))
_ARMS = _model(feeds=("B", "loop", "y0", "runway"))
_CERTIFY = _model(use="certify")
class _ThreeGears(_Checked):
    """A value for each of the three gears: nose, left main, right main."""

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.nose, self.left, self.right)


@dataclass(frozen=True)
class PerGear(_ThreeGears):
    """A positive value for each of the three gears: nose, left main, right main."""

    nose: float = _f("", "positive")
    left: float = _f("", "positive")
    right: float = _f("", "positive")


@dataclass(frozen=True)
class TyreDamping(_ThreeGears):
    """Tyre damping of each gear [N·s/m], zero by default (physical model only)."""

    nose: float = _f("N·s/m", "nonnegative", default=0.0)
    left: float = _f("N·s/m", "nonnegative", default=0.0)
    right: float = _f("N·s/m", "nonnegative", default=0.0)


def _gear_table(name: str, unit: str, rule: str, doc: str, check=None) -> type:
    """A table of one value per gear [``unit``], each passing ``rule``, unset (NaN) by default."""
    namespace = {"__doc__": doc, "__module__": __name__}
    if check is not None:
        namespace["_cross_check"] = check
    return make_dataclass(name, [(g, float, _f(unit, rule, default=math.nan)) for g in GEARS], bases=(_ThreeGears,),
                          frozen=True, namespace=namespace)


def _whole_wheels(self) -> list[str]:
    return [f".{g} = {v:g}: must be a whole number" for g, v in zip(GEARS, self.as_tuple())
            if math.isfinite(v) and v != int(v)]


# The wheels and the gears' fore-aft flexibility (physical model with a forward speed, SPEC §8)
WheelCount = _gear_table("WheelCount", "1", "positive", "Wheels on each gear (whole numbers).", _whole_wheels)
WheelInertia = _gear_table("WheelInertia", "kg·m²", "positive", "Polar moment of inertia of one wheel of each gear "
                           "[kg·m²]: tyre, wheel and the brake's rotating parts.")
RollingRadius = _gear_table("RollingRadius", "m", "positive", "Rolling radius of each gear's tyres [m].")
ForeAftStiffness = _gear_table("ForeAftStiffness", "N/m", "positive", "Fore-aft bending stiffness of each gear at its "
                               "axle [N/m].")
ForeAftDamping = _gear_table("ForeAftDamping", "N·s/m", "nonnegative", "Fore-aft bending damping of each gear at its "
                             "axle [N·s/m].")
ForeAftMass = _gear_table("ForeAftMass", "kg", "positive", "Effective mass of each gear moving fore-aft with its "
                          "axle [kg].")
LateralStiffness = _gear_table("LateralStiffness", "N/m", "positive", "Lateral (sideways) bending stiffness of each "
                               "gear at its axle [N/m].")
LateralDamping = _gear_table("LateralDamping", "N·s/m", "nonnegative", "Lateral bending damping of each gear at its "
                             "axle [N·s/m].")
LateralMass = _gear_table("LateralMass", "kg", "positive", "Effective mass of each gear moving sideways with its "
                          "axle [kg].")
CorneringStiffness = _gear_table("CorneringStiffness", "1/rad", "positive", "Cornering stiffness of each gear's "
                                 "tyres per unit vertical load [1/rad]: the side force's slope in the slip angle.")
#: the aircraft fields a forward speed needs, each a table of one value per gear
ROLLING_FIELDS = ("wheels", "wheel_inertia", "rolling_radius", "fore_aft_stiffness", "fore_aft_damping",
                  "fore_aft_mass", "lateral_stiffness", "lateral_damping", "lateral_mass", "cornering_stiffness")


def _rolling(column: str) -> dict:
    """A per-gear parameter of the rolling wheels: in the model only with a forward speed (``applies="rolling"``)."""
    return _model(column, fill=1.0, applies="rolling")


@dataclass(frozen=True)
class GearStrokes(_ThreeGears):
    """Stroke the airframe leaves each gear's strut [m]."""

    nose: float = _f("m", "positive")
    left: float = _f("m", "positive")
    right: float = _f("m", "positive")


@dataclass(frozen=True)
class GearLoads(_ThreeGears):
    """Limit load of each gear [N]: its largest vertical ground reaction and strut force in a limit landing."""

    nose: float = _f("N", "positive")
    left: float = _f("N", "positive")
    right: float = _f("N", "positive")


@dataclass(frozen=True)
class Limits(_Checked):
    """What the landing cases of ``activegear certify`` are checked against (docs/certification.md).

    The limit landings (CS-25 / 14 CFR §25.473–§25.483) must keep every gear load
    within ``limit_load``, every stroke within ``stroke`` and the load factor at the
    centre of gravity within ``limit_load_factor``; the reserve-energy landing
    (§25.723(b)) every load within ``ultimate_factor`` times the limit load, with no
    strut bottoming.
    """

    stroke: GearStrokes = _table(GearStrokes, "Available stroke of each gear, m.")
    limit_load: GearLoads = _table(GearLoads, "Limit load of each gear, N.")
    limit_load_factor: float = _f("1", "above_one", "Limit load factor at the centre of gravity, n = 1 − z̈/g.")
    ultimate_factor: float = _f("1", "at_least_one", "Ultimate over limit load (§25.303: 1.5).", default=1.5)


#: read by the simulation's response (the tyres' bottoming and load), not by the model
_RESPONSE = _model(use="response")
#: Raymer's footprint rule: a tyre's contact area is ``TYRE_FOOTPRINT·sqrt(w·d)·δ`` (Raymer 2018 §11.2).
TYRE_FOOTPRINT = 2.3


@dataclass(frozen=True)
class Tyre(_Checked):
    """The tyres of one gear, from their size and pressure.

    Each tyre carries its inflation pressure over its footprint, whose area grows with
    the deflection ``δ`` as ``2.3·sqrt(w·d)·δ`` (Raymer, *Aircraft Design: A Conceptual
    Approach*, 6th ed., 2018, §11.2): ``F = 2.3·p·sqrt(w·d)·δ``, a stiffness
    ``2.3·p·sqrt(w·d)`` per tyre; the gear's is that of its tyres that are not flat.
    A tyre bottoms (its rim reaches the runway) at ``δ = (d − d_rim)/2``.
    """

    wheels: float = _f("1", "positive", "Number of tyres on the gear (a whole number).", model=_model(
        feeds=("tyre_stiffness",)))
    outer_diameter: float = _f("m", "positive", "Outer diameter of the unloaded tyre [d].",
                               model=_model(feeds=("tyre_stiffness",)))
    section_width: float = _f("m", "positive", "Section width of the tyre [w].", model=_model(feeds=("tyre_stiffness",)))
    rim_diameter: float = _f("m", "positive", "Rim diameter [d_rim]: the tyre bottoms at (d − d_rim)/2.",
                             model=_RESPONSE)
    pressure: float = _f("Pa", "pressure", "Inflation pressure (gauge) [p].", model=_model(feeds=("tyre_stiffness",)))
    rated_load: float = _f("N", "positive", "Rated load of one tyre (the manufacturer's): the peak tyre load is "
                           "reported against it.", default=math.nan, model=_RESPONSE)
    deflated: float = _f("1", "nonnegative", "Tyres of the gear that are flat (CS/14 CFR §25.511): they carry "
                         "nothing.", default=0.0, model=_model(feeds=("tyre_stiffness",)))

    between_fields = ("`wheels` and `deflated` whole numbers, `deflated` < `wheels`.",
                      "`rim_diameter` < `outer_diameter`.")

    @property
    def stiffness(self) -> float:
        """The gear's tyre stiffness [N/m]: ``2.3·p·sqrt(w·d)`` for each tyre that is not flat."""
        per_tyre = TYRE_FOOTPRINT * self.pressure * math.sqrt(self.section_width * self.outer_diameter)
        return (self.wheels - self.deflated) * per_tyre

    @property
    def max_deflection(self) -> float:
        """Deflection [m] at which the tyre bottoms: its rim on the runway, ``(d − d_rim)/2``."""
        return 0.5 * (self.outer_diameter - self.rim_diameter)

    def _cross_check(self) -> list[str]:
        if self.wheels != int(self.wheels):
            return [f".wheels = {self.wheels:g}: must be a whole number"]
        if self.deflated != int(self.deflated) or not self.deflated < self.wheels:
            return [f".deflated = {self.deflated:g}: must be a whole number below wheels = {self.wheels:g}"]
        if not self.rim_diameter < self.outer_diameter:
            return [f".rim_diameter = {self.rim_diameter:g} m: must be below outer_diameter = "
                    f"{self.outer_diameter:g} m"]
        return []


@dataclass(frozen=True)
class Tyres(_Checked):
    """The tyres of each gear (nose, left main, right main), from their size and pressure."""

    nose: Tyre = _table(Tyre, "Nose gear's tyres.")
    left: Tyre = _table(Tyre, "Left main gear's tyres.")
    right: Tyre = _table(Tyre, "Right main gear's tyres.")

    def as_tuple(self) -> tuple[Tyre, Tyre, Tyre]:
        return (self.nose, self.left, self.right)


_NO_TYRE_STIFFNESS = PerGear(math.nan, math.nan, math.nan)


@dataclass(frozen=True)
class Aircraft(_Checked):
    """Rigid airframe on three gears (paper Table 5 names in brackets).

    The sprung mass bounces (z, positive down), pitches (theta, nose up) and
    rolls (phi, right wing down); each gear is an unsprung mass on a linear tyre.
    """

    name: str = _str("Aircraft name.")
    sprung_mass: float = _f("kg", "positive", "Airframe (sprung) mass [M].", model=_MASS)
    pitch_inertia: float = _f("kg·m²", "positive", "Pitch moment of inertia [paper: Ixx].", model=_MASS)
    roll_inertia: float = _f("kg·m²", "positive", "Roll moment of inertia [paper: Iyy].", model=_MASS)
    nose_gear_arm: float = _f("m", "positive", "Nose gear ahead of the centre of gravity [a].", model=_ARMS)
    main_gear_arm: float = _f("m", "positive", "Main gears behind the centre of gravity [b].", model=_ARMS)
    left_gear_arm: float = _f("m", "positive", "Left main gear left of the centreline [d].", model=_ARMS)
    right_gear_arm: float = _f("m", "positive", "Right main gear right of the centreline [e].", model=_ARMS)
    unsprung_mass: PerGear = _table(PerGear, "Unsprung mass of each gear [m1, m2, m3], kg.", unit="kg", model=_MASS)
    tyre_stiffness: PerGear = _table(PerGear, "Tyre stiffness of each gear [kt1, kt2, kt3], N/m; with a `tyres` "
                                     "table, derived from it.", default=_NO_TYRE_STIFFNESS, unit="N/m",
                                     model=_model("tyre_stiffness"))
    tyres: Tyres | None = _table(Tyres, "Each gear's tyres by size and pressure (instead of tyre_stiffness).",
                                 default=None)
    tyre_damping: TyreDamping = _table(TyreDamping, "Tyre damping of each gear, N·s/m (physical model).",
                                       default=TyreDamping(), model=_model("tyre_damping", applies="physical"))
    wheels: WheelCount = _table(WheelCount, "Wheels on each gear, with a forward speed; with a `tyres` table, "
                                "its wheels.", default=WheelCount(), unit="1", model=_rolling("wheels"))
    wheel_inertia: WheelInertia = _table(WheelInertia, "Polar moment of inertia of one wheel, kg·m², with a forward "
                                         "speed.", default=WheelInertia(), unit="kg·m²", model=_rolling("wheel_inertia"))
    rolling_radius: RollingRadius = _table(RollingRadius, "Rolling radius of the tyres, m, with a forward speed.",
                                           default=RollingRadius(), unit="m", model=_rolling("rolling_radius"))
    fore_aft_stiffness: ForeAftStiffness = _table(ForeAftStiffness, "Fore-aft bending stiffness of the gear at its "
                                                  "axle, N/m, with a forward speed.", default=ForeAftStiffness(),
                                                  unit="N/m", model=_rolling("fore_aft_stiffness"))
    fore_aft_damping: ForeAftDamping = _table(ForeAftDamping, "Fore-aft bending damping of the gear at its axle, "
                                              "N·s/m, with a forward speed.", default=ForeAftDamping(), unit="N·s/m",
                                              model=_rolling("fore_aft_damping"))
    fore_aft_mass: ForeAftMass = _table(ForeAftMass, "Effective mass moving fore-aft with the axle, kg, with a "
                                        "forward speed.", default=ForeAftMass(), unit="kg",
                                        model=_rolling("fore_aft_mass"))
    lateral_stiffness: LateralStiffness = _table(LateralStiffness, "Lateral (sideways) bending stiffness of the gear "
                                                 "at its axle, N/m, with a forward speed.", default=LateralStiffness(),
                                                 unit="N/m", model=_rolling("lateral_stiffness"))
    lateral_damping: LateralDamping = _table(LateralDamping, "Lateral bending damping of the gear at its axle, N·s/m, "
                                             "with a forward speed.", default=LateralDamping(), unit="N·s/m",
                                             model=_rolling("lateral_damping"))
    lateral_mass: LateralMass = _table(LateralMass, "Effective mass moving sideways with the axle, kg, with a forward "
                                       "speed.", default=LateralMass(), unit="kg", model=_rolling("lateral_mass"))
    cornering_stiffness: CorneringStiffness = _table(CorneringStiffness, "Cornering stiffness of the tyres per unit "
                                                     "vertical load, 1/rad, with a forward speed.",
                                                     default=CorneringStiffness(), unit="1/rad",
                                                     model=_rolling("cornering_stiffness"))
    yaw_inertia: float = _f("kg·m²", "positive", "Yaw moment of inertia, with a forward speed (sway and yaw).",
                            default=math.nan, model=_model("yaw_inertia", fill=1.0, applies="rolling"))
    landing_mass: float = _f("kg", "positive", "Design landing mass, as the sprung mass of the landing cases "
                             "(certify, droptest).", default=math.nan, model=_CERTIFY)
    takeoff_mass: float = _f("kg", "positive", "Design take-off mass, as the sprung mass (certify).",
                             default=math.nan, model=_CERTIFY)
    cg_height: float = _f("m", "positive", "Centre of gravity above the ground, gear static (the nose gear's "
                          "drop weight, former §25.725(b)(2); with a forward speed, the drag's arm about the "
                          "centre of gravity).", default=math.nan, model=_CERTIFY)
    limits: Limits | None = _table(Limits, "Strokes, limit loads and load factor of the landing cases (certify).",
                                   default=None, model=_CERTIFY)

    between_fields = ("`takeoff_mass` >= `landing_mass` where both are given.",
                      "Either `tyre_stiffness` or `tyres`; either `wheels` or `tyres`.")

    def __post_init__(self):
        if self.tyres is not None:  # the stiffness of the tyres' law, for every reader of tyre_stiffness
            object.__setattr__(self, "tyre_stiffness", PerGear(*(t.stiffness for t in self.tyres.as_tuple())))
            object.__setattr__(self, "wheels", WheelCount(*(t.wheels for t in self.tyres.as_tuple())))

    @classmethod
    def _required(cls, data: dict) -> dict[str, str]:
        return {} if data.get("tyres") is not None else {"tyre_stiffness": "or a tyres table"}

    @property
    def derived(self) -> tuple[str, ...]:
        return () if self.tyres is None else ("tyre_stiffness", "wheels")

    @classmethod
    def _conflicts(cls, data: dict) -> list[str]:
        tyres = data.get("tyres") is not None
        return [f".tyres: give either {name} or tyres, not both" for name in ("tyre_stiffness", "wheels")
                if tyres and data.get(name) is not None]

    def _cross_check(self) -> list[str]:
        if self.takeoff_mass < self.landing_mass:  # False where either is unset (NaN)
            return [f".takeoff_mass = {self.takeoff_mass:g} kg: must be >= landing_mass = {self.landing_mass:g} kg"]
        return []


# ----------------------------------------------------------------------------- design
STRUT_TYPES = ("linear", "oleo")
_ORIFICE = _model(feeds=("orifice", "rebound_orifice"))
_ACTUATOR = _model(feeds=("qc", "c1", "c2"))
_SUPPLY = _model(feeds=("qc", "c1", "c2", "pressure_drop"))


#: Most points of a metering pin's table.
MAX_PIN_POINTS = 16


@dataclass(frozen=True)
class MeteringPin(_Checked):
    """The compression orifice's area along the stroke, as a metering pin shapes it.

    ``area[k]`` at ``stroke[k]``; between points a monotone cubic (PCHIP, Fritsch and
    Carlson 1980): it keeps the table's monotonicity and never overshoots it, so the
    area stays positive and within its neighbours' values, and the orifice force is
    continuous with a continuous slope. Outside the table the area is its end values.
    """

    stroke: tuple[float, ...] = _array("m", "nonnegative", "Stroke of each point, strictly increasing.")
    area: tuple[float, ...] = _array("m²", "positive", "Orifice area at each point.")

    between_fields = (f"`stroke` and `area` of the same length, 2 to {MAX_PIN_POINTS} points; `stroke` strictly "
                      "increasing.",)

    def _cross_check(self) -> list:
        if len(self.stroke) != len(self.area):
            return [Violation(".area", list(self.area), f"must have as many points as stroke ({len(self.stroke)})",
                              "{path}: {expected}, got " + str(len(self.area)))]
        if not 2 <= len(self.stroke) <= MAX_PIN_POINTS:
            return [Violation(".stroke", list(self.stroke), f"must have 2 to {MAX_PIN_POINTS} points",
                              "{path}: {expected}, got " + str(len(self.stroke)))]
        for k in range(1, len(self.stroke)):
            if not self.stroke[k] > self.stroke[k - 1]:
                return [Violation(f".stroke[{k}]", self.stroke[k], "must be strictly increasing",
                                  f"{{path}} = {self.stroke[k]:g} m: {{expected}} (after {self.stroke[k - 1]:g} m)")]
        return []


@dataclass(frozen=True)
class OleoStrut(_Checked):
    """Oleo-pneumatic strut (SPEC §7): polytropic gas spring, orifice damping, seal friction.

    With the stroke ``s`` (strut travel, 0 at full extension)::

        F = Aa·(p0·(V0/(V0 − Aa·s))^n − p_atm)                  gas spring
          + ρ·Ah³/(2·(Cd·Ao)²)·ṡ·|ṡ|                            orifice (Ao_rebound when ṡ < 0)
          + μ·|gas force|·tanh(ṡ/v_ε)                            seal friction
          − top-out stop                                         (physical model)

    At ``s = 0`` the strut rests on its top-out stop, a stiff damped contact that
    carries the gas preload and the hanging gear's weight: below that load the strut
    does not move (beyond the stop's deflection of a few millimetres).
    """

    piston_area: float = _f("m²", "positive", "Area that compresses the gas [Aa].", model=_model("piston_area"))
    gas_pressure: float = _f("Pa", "pressure", "Absolute gas pressure at full extension [p0].",
                             exceeds=ATMOSPHERIC_PRESSURE, model=_model("gas_pressure"))
    gas_volume: float = _f("m³", "positive", "Gas volume at full extension [V0].",
                           model=_model("gas_volume", fill=1.0))
    hydraulic_area: float = _f("m²", "positive", "Area that pushes oil through the orifice [Ah].", model=_ORIFICE)
    orifice_area: float = _f("m²", "positive", "Orifice area in compression [Ao] (a metering_pin replaces it "
                             "there).", model=_ORIFICE)
    rebound_orifice_area: float = _f("m²", "positive", "Orifice area in rebound; default: orifice_area.",
                                     default=math.nan,
                                     model=_model(feeds=("rebound_orifice",), default_from="orifice_area"))
    polytropic_index: float = _f("1", "polytropic", "Polytropic index of the gas [n], 1 (isothermal) to 1.4.",
                                 default=1.1, model=_model("polytropic_index", fill=1.0))
    discharge_coefficient: float = _f("1", "fraction", "Discharge coefficient of the orifice [Cd].", default=0.7,
                                      model=_ORIFICE)
    oil_density: float = _f("kg/m³", "density", "Density of the oil [ρ].", default=850.0, model=_ORIFICE)
    friction: float = _f("1", "nonnegative", "Seal friction coefficient on the gas force [μ].", default=0.0,
                         model=_model("friction"))
    friction_velocity: float = _f("m/s", "positive", "Velocity scale of the friction's tanh [v_ε].", default=0.01,
                                  model=_model("friction_velocity", fill=1.0))
    top_out_stiffness: float = _f("N/m", "positive", "Stiffness of the top-out stop at full extension, which "
                                  "carries the gas preload; default 100 times the gas spring's stiffness at full "
                                  "extension.", default=math.nan,
                                  model=_model(feeds=("top_out_stiffness",), fill=math.nan))
    metering_pin: MeteringPin | None = _table(MeteringPin, "Orifice area along the stroke in compression "
                                              "(replaces orifice_area there); rebound keeps its own orifice.",
                                              default=None)

    between_fields = (f"`gas_pressure` above the atmospheric pressure ({ATMOSPHERIC_PRESSURE:g} Pa): the gas must "
                      "push the strut out.",
                      "A `metering_pin`'s areas below `hydraulic_area` and `piston_area`: the pin meters the flow "
                      "the piston drives.")

    @property
    def gas_length(self) -> float:
        """Length of the gas column at full extension, ``V0/Aa`` [m]: the stroke must stay below it."""
        return self.gas_volume / self.piston_area

    @property
    def rebound_area(self) -> float:
        return self.orifice_area if math.isnan(self.rebound_orifice_area) else self.rebound_orifice_area

    def _cross_check(self) -> list[str]:
        atmospheric = _limit(OleoStrut, "gas_pressure", "exceeds")
        if not self.gas_pressure > atmospheric:
            return [f".gas_pressure = {self.gas_pressure:g} Pa: must exceed the atmospheric {atmospheric:g} Pa"]
        if self.metering_pin is not None:
            bound = min(self.hydraulic_area, self.piston_area)
            which = "hydraulic_area" if self.hydraulic_area <= self.piston_area else "piston_area"
            for k, a in enumerate(self.metering_pin.area):
                if not a < bound:
                    return [Violation(f".metering_pin.area[{k}]", a, f"must be below {which} = {bound:g} m²",
                                      f"{{path}} = {a:g} m²: {{expected}}")]
        return []


@dataclass(frozen=True)
class GearDesign(_Checked):
    """Strut of one gear type, passive or active.

    A gear is active when its PID gains and supply pressures are given (all five
    or none). The valve command is negative feedback on the strut's own motion,
    ``l = kp*rv + ki*rd + kd*ra`` (the paper's Eq. 20 with the sign that adds
    damping): with positive gains the actuator force opposes the relative motion.

    ``type = "linear"`` (default) is the paper's spring–damper ``ks·rd + cs·rv``;
    ``type = "oleo"`` adds an oleo-pneumatic strut (table ``oleo``), with ``ks`` and
    ``cs`` (default 0) as a spring and damper in parallel. A finite ``stroke`` adds
    an end stop of stiffness ``stop_stiffness`` past it; an oleo strut also has a
    top-out stop at full extension that carries its preload (both: physical model only).
    """

    ks: float = _f("N/m", "positive", "Strut stiffness (oleo: parallel spring, default 0).", default=math.nan,
                   model=_model("ks"))
    cs: float = _f("N·s/m", "nonnegative", "Strut damping (oleo: parallel damper, default 0).", default=math.nan,
                   model=_model("cs"))
    kp: float = _f("s", "gain", "Proportional gain on relative velocity (m of valve per m/s).", default=math.nan,
                   model=_model("kp", applies="active"))
    ki: float = _f("1", "gain", "Integral gain on relative displacement (m of valve per m).", default=math.nan,
                   model=_model("ki", applies="active"))
    kd: float = _f("s²", "gain", "Derivative gain on relative acceleration (m of valve per m/s²).", default=math.nan,
                   model=_model("kd", applies="active"))
    psh: float = _f("Pa", "pressure", "High (accumulator) pressure.", default=math.nan, model=_SUPPLY)
    psl: float = _f("Pa", "pressure0", "Low (reservoir) pressure.", default=math.nan, model=_SUPPLY)
    type: str = _str("Strut type.", default="linear", choices=STRUT_TYPES)
    stroke: float = _f("m", "limit", "Available stroke; inf = none (the end stop is then never reached).",
                       default=math.inf, model=_model("stroke"))
    stop_stiffness: float = _f("N/m", "positive", "Stiffness of the end stop past the stroke; default 100 times "
                               "the strut's stiffness at full extension (oleo: 10 times the gas spring's at full "
                               "stroke, metal to metal).", default=math.nan,
                               model=_model(feeds=("stop_stiffness",), fill=math.nan))
    oleo: OleoStrut | None = _table(OleoStrut, "Oleo-pneumatic strut (type = \"oleo\").", default=None)

    between_fields = (
        '`type = "linear"` needs `ks` and `cs`; `type = "oleo"` needs the `oleo` table (`ks` and `cs` then '
        "default to 0).",
        "An active gear gives all five of `kp`, `ki`, `kd`, `psh`, `psl`; a passive gear none of them.",
        "`psh` > `psl`.",
        'The `oleo` table only with `type = "oleo"`.',
        '`type = "oleo"`: a finite `stroke`, below the gas column\'s length `gas_volume / piston_area`.',
    )

    @property
    def active(self) -> bool:
        return not math.isnan(self.kp)

    @classmethod
    def _required(cls, data: dict) -> dict[str, str]:
        if data.get("type", "linear") == "oleo":
            return {"oleo": 'type = "oleo" needs the oleo table'}
        return {"ks": "a linear strut needs ks and cs", "cs": "a linear strut needs ks and cs"}

    def _cross_check(self) -> list[str]:
        names = ("kp", "ki", "kd", "psh", "psl")
        given = [n for n in names if not math.isnan(getattr(self, n))]
        if given and len(given) < len(names):
            missing = [n for n in names if n not in given]
            return [f"an active gear needs all of kp, ki, kd, psh, psl; missing: {', '.join(missing)}"]
        if given and not self.psh > self.psl:
            return [f"psh = {self.psh:g} Pa must be > psl = {self.psl:g} Pa"]
        if self.type == "linear" and self.oleo is not None:
            return ['.oleo: only for type = "oleo"']
        if self.type == "oleo":
            if not math.isfinite(self.stroke):
                return ['.stroke: an oleo strut needs a finite stroke']
            if not self.stroke < self.oleo.gas_length:
                return [f".stroke = {self.stroke:g} m: must be below the gas column's length "
                        f"gas_volume/piston_area = {self.oleo.gas_length:g} m"]
        return []


@dataclass(frozen=True)
class Actuator(_Checked):
    """Hydraulic actuator and servo-valve constants (paper Eq. 17), shared by all gears.

    ``f = ka*Q + kb*Q*|Q|`` with ``Q = cd*w*l*sqrt((psh - psl)/rho)``. The paper gives
    no values; the defaults and their reasoning are in ``docs/actuator.md``.
    """

    ka: float = _f("N·s/m³", "coefficient", "Linear force per unit flow.", default=3.0e5, model=_ACTUATOR)
    kb: float = _f("N·s²/m⁶", "coefficient", "Quadratic force per unit flow squared.", default=3.0e4,
                   model=_ACTUATOR)
    cd: float = _f("1", "fraction", "Discharge coefficient of the valve orifice.", default=0.61, model=_ACTUATOR)
    w: float = _f("m", "port", "Area gradient of the servo valve (port width).", default=0.02, model=_ACTUATOR)
    rho: float = _f("kg/m³", "density", "Hydraulic fluid density.", default=850.0, model=_ACTUATOR)
    valve_limit: float = _f("m", "limit", "Largest valve displacement |l|; inf = no limit.", default=math.inf,
                            model=_model(feeds=("valve_limit",)))
    force_limit: float = _f("N", "limit", "Largest actuator force |f|; inf = no limit.", default=math.inf,
                            model=_model("force_limit"))
    flow_limit: float = _f("m³/s", "limit", "Largest valve flow |Q|; inf = no limit.", default=math.inf,
                           model=_model(feeds=("valve_limit",)))


@dataclass(frozen=True)
class Design(_Checked):
    """Struts, controllers and actuator of the nose gear and the (identical) main gears."""

    name: str = _str("Design name.")
    nose: GearDesign = _table(GearDesign, "Nose gear strut.")
    main: GearDesign = _table(GearDesign, "Main gears' strut (left and right alike).")
    actuator: Actuator = _table(Actuator, "Actuator constants.", default=Actuator())
    description: str = _str("Free text.", default="", multiline=True)

    @property
    def active(self) -> bool:
        return self.nose.active or self.main.active

    def gear(self, index: int) -> GearDesign:
        """Strut of gear ``index`` (0 nose, 1 left, 2 right).

        Parameters
        ----------
        index : int
            0 nose, 1 left, 2 right.

        Returns
        -------
        GearDesign
            The nose strut for 0, the main strut otherwise.
        """
        return self.nose if index == 0 else self.main


# ----------------------------------------------------------------------------- scenario
TOUCHDOWN_MODES = ("simultaneous", "sequential")
_ATTITUDE = _model(feeds=("y0", "runway", "tyre_gap"))
MODELS = ("paper", "physical")


@dataclass(frozen=True)
class Scenario(_Checked):
    """Initial conditions of a touchdown.

    ``touchdown = "simultaneous"`` is the paper's literal linear model: the
    attitude is an initial displacement of the airframe and every tyre acts from
    t = 0 in tension and compression. ``"sequential"``: the attitude sets each
    tyre's initial height above the runway, so the gears meet the ground in turn;
    a tyre pushes only until it first meets the runway and stays in (linear)
    contact from then on, as in the level landing.
    """

    name: str = _str("Scenario name.")
    sink_speed: float = _f("m/s", "sink", "Vertical speed at touchdown, positive down.", default=3.0,
                           model=_model(feeds=("y0", "energy0")))
    pitch_deg: float = _f("deg", "angle", "Initial pitch, nose up.", default=0.0, model=_ATTITUDE)
    roll_deg: float = _f("deg", "angle", "Initial roll, right wing down (negative: left main first).", default=0.0,
                         model=_ATTITUDE)
    mass_factor: float = _f("1", "positive", "Factor on the sprung mass (inertias unchanged).", default=1.0,
                            model=_MASS)
    duration: float = _f("s", "positive", "Simulated time.", default=10.0, at_most=600.0, model=_model(use="grid"))
    touchdown: str = _str("How the attitude enters (paper model).", default="simultaneous", choices=TOUCHDOWN_MODES)
    model: str = _str("The paper's linear model, or the physical touchdown (SPEC §7).", default="paper",
                      choices=MODELS)
    lift_decay_time: float = _f("s", "limit", "Time over which lift falls to lift_end (physical model); "
                                "inf: lift stays equal to weight.", default=1.0, model=_model("lift_decay_time"))
    lift_end: float = _f("1", "nonnegative", "Lift left after the decay, as a fraction of the weight.", default=0.0,
                         at_most=1.0, model=_model("lift_end"))
    lift_start: float = _f("1", "nonnegative", "Lift at touchdown, as a fraction of the weight (physical model); "
                           "1: lift equals weight (SPEC §7).", default=1.0, at_most=1.0, model=_model("lift_start"))
    seat_x: float = _f("m", "finite", "Comfort measured this far ahead of the centre of gravity.", default=0.0,
                       model=_model("seat_x"))
    forward_speed: float = _f("m/s", "nonnegative", "Forward ground speed at touchdown (physical model): the wheels "
                              "spin up from rest against the tyres' friction; 0: no wheel rotation, no drag.",
                              default=0.0, at_most=150.0, model=_model("forward_speed"))
    tyre_friction: float = _f("1", "nonnegative", "Friction coefficient of the tyres on the runway in a full skid "
                              "[μ_max], at most 1; the friction law holds it to 0.8 (14 CFR §25.473(e)).",
                              default=0.8, at_most=1.0, model=_model("tyre_friction"))
    skid_velocity: float = _f("m/s", "positive", "Skid velocity at which the friction reaches tanh(1) = 76 % of "
                              "μ_max [v_μ].", default=3.0, model=_model("skid_velocity", fill=1.0))
    rolling_resistance: float = _f("1", "nonnegative", "Rolling resistance of the tyres [μ_r], at most 0.1: a torque "
                                   "μ_r·V·r against each wheel's spin, a drag μ_r·V once rolling.", default=0.0,
                                   at_most=0.1, model=_model("rolling_resistance"))
    brake_torque: float = _f("N·m", "nonnegative", "Brake torque on each main gear's wheels from touchdown (0: "
                             "brakes off); it fades as a wheel stops, T·tanh(ω/(1 rad/s)).", default=0.0,
                             model=_model("brake_torque"))
    drift_speed: float = _f("m/s", "finite", "Sideways ground speed at touchdown, positive to the right (physical "
                            "model, with a forward speed).", default=0.0, model=_model("drift_speed"))
    crab_angle: float = _f("deg", "angle", "Heading at touchdown right of the runway's direction (physical model, "
                           "with a forward speed): the tyres slip sideways at the forward speed.", default=0.0,
                           model=_model("crab_angle"))
    description: str = _str("Free text.", default="", multiline=True)

    @property
    def pitch(self) -> float:
        """Initial pitch [rad]."""
        return math.radians(self.pitch_deg)

    @property
    def roll(self) -> float:
        """Initial roll [rad]."""
        return math.radians(self.roll_deg)

    @property
    def physical(self) -> bool:
        return self.model == "physical"

    @property
    def rolling(self) -> bool:
        """The wheels roll: a forward speed in the physical model (SPEC §8)."""
        return self.physical and self.forward_speed > 0.0

    def _cross_check(self) -> list[str]:
        problems = []
        longest = _limit(Scenario, "duration", "at_most")
        if self.duration > longest:
            problems.append(Violation(".duration", self.duration, f"must be <= {longest:g} s",
                                      "{path} = {value:g} s: {expected}"))
        for name in ("lift_end", "lift_start", "tyre_friction", "forward_speed", "rolling_resistance"):  # lift not exceeding weight (§25.473(b))
            most = _limit(Scenario, name, "at_most")
            if getattr(self, name) > most:
                problems.append(Violation(f".{name}", getattr(self, name), f"must be <= {most:g}",
                                          "{path} = {value:g}: {expected}"))
        return problems


def with_changes(obj, **changes):
    """Copy of a frozen config object with some fields changed, validated again."""
    new = replace(obj, **changes)
    problems = [replace(p, path=p.path.removeprefix(".")) if isinstance(p, Violation) else p
                for p in new._cross_check()]
    if problems:
        raise ConfigError(problems)
    return new
