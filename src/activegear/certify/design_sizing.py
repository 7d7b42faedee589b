"""A passive oleo design sized on its drop tests and then on the aircraft's landing cases.

:func:`~activegear.certify.sizing.size_oleo_gear` holds each gear's drop test: one gear
under its drop weight. The landing cases of :func:`~activegear.certify.run.certify` land
the whole aircraft on its three gears at once, and their limits are the aircraft's: the
load factor at the centre of gravity, ``1 + ΣF/W`` with lift equal to weight, sums the
gears' reactions, each of which may stay within its own drop's design load while their
sum exceeds ``(n_limit − 1)·W`` (the nose gear's drop weight carries the 0.25 g forward
load, the main gear's the nose wheel clear: neither is its share of the three-point
landing). :func:`size_oleo_design` therefore flies every landing case with the sized
struts and, while one fails, does what a landing-gear engineer does and sizes again:

- the load factor too high: every gear being sized gets a lower design load, by
  ``(1 − load_margin)·(n_limit − 1)/(n_peak − 1)`` of the worst case (the reactions scale
  with the load their struts are tuned to); the drop sizing then lengthens the stroke to
  absorb the same energy at the lower load and re-tunes the metering pin;
- a gear's load above its limit (or ultimate) load: that gear's design load, by
  ``(1 − load_margin)·allowed/peak``;
- a gear bottomed or past its stroke: the reserve drop must leave ``STROKE_MARGIN_STEP``
  more of that gear's stroke unused (a longer stroke).

Nothing else can be adjusted (a failed simulation, a gear kept from the base design):
the sizing stops and reports the cases that fail. The landing cases are flown with the
sized struts' strokes as the available strokes: the installation follows the sized gear
(:attr:`OleoDesignSizing.longer_than_available` lists where that exceeds the aircraft's
``[limits.stroke]``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from activegear.certify.cases import CertifySettings
from activegear.certify.limits import required_limits
from activegear.certify.sizing import GEAR_TYPES, GearSizingTargets, OleoGearSizing, gear_design_load, size_oleo_gear
from activegear.config.schema import Aircraft, Design

#: most rounds of drop sizing and landing cases
LANDING_ROUNDS = 6
#: stroke margin [fraction of the stroke] a gear's reserve drop must keep more after it bottoms in a landing case
STROKE_MARGIN_STEP = 0.05
#: gear index -> gear type
_GEAR_TYPE = {i: g for g, index in GEAR_TYPES.items() for i in index}


@dataclass
class OleoDesignSizing:
    """A passive oleo design sized by :func:`size_oleo_design`.

    Attributes
    ----------
    design : Design
        The base design with the sized struts.
    gears : dict of str to OleoGearSizing
        The drop sizing of each sized gear in the last round.
    certification : CertificationResult
        The landing cases of the last round (available strokes: the sized struts').
    rounds : list of dict
        Each round: ``design_load`` and ``stroke_margin`` of each sized gear ([N], [1]),
        ``load_factor_peak`` (the highest over the limit landings) and ``failures`` (texts).
    longer_than_available : dict of str to tuple of float
        Sized gears whose stroke exceeds the aircraft's ``[limits.stroke]``: ``(stroke, available)`` [m].
    message : str
        Why the sizing stopped: every case passes, the rounds ran out, or a failure no adjustment reaches.
    """

    design: Design
    gears: dict[str, OleoGearSizing]
    certification: object
    rounds: list[dict]
    longer_than_available: dict
    message: str = ""

    @property
    def passed(self) -> bool:
        """Every landing case passes."""
        return self.certification.passed

    @property
    def holds(self) -> bool:
        """Every landing case passes and every gear's drop checks hold."""
        return self.passed and all(z.holds for z in self.gears.values())

    @property
    def failures(self) -> list[str]:
        """The landing cases' failures of the last round, ``"case: reason"``."""
        return self.rounds[-1]["failures"]


def installed(aircraft: Aircraft, design: Design, gears: Sequence[str]) -> Aircraft:
    """``aircraft`` with the strokes of ``design``'s ``gears`` as its available strokes."""
    limits = required_limits(aircraft)
    strokes = list(limits.stroke.as_tuple())
    for g in gears:
        for i in GEAR_TYPES[g]:
            strokes[i] = design.gear(i).stroke
    return replace(aircraft, limits=replace(limits, stroke=type(limits.stroke)(*strokes)))


def _adjustments(result, limits, gears, margin: float) -> tuple[dict, set, list[str]]:
    """From a failed certification: design-load factors per gear, gears needing more stroke, failures not adjustable."""
    scale, stroke, fixed = {}, set(), []
    for c in result.designs[0].cases:
        for f in c.failures:
            gear = None if f.gear is None else _GEAR_TYPE[f.gear]
            if f.criterion == "load_factor":
                k = (1.0 - margin) * (limits.limit_load_factor - 1.0) / (c.load_factor_peak - 1.0)
                for g in gears:
                    scale[g] = min(scale.get(g, 1.0), k)
            elif f.criterion == "load" and gear in gears:
                allowed = (limits.ultimate_factor if c.case.reserve else 1.0) * limits.limit_load.as_tuple()[f.gear]
                peak = max(c.strut_force_peak[f.gear], c.tyre_force_peak[f.gear])
                scale[gear] = min(scale.get(gear, 1.0), (1.0 - margin) * allowed / peak)
            elif f.criterion in ("bottomed", "stroke") and gear in gears:
                stroke.add(gear)
            else:
                fixed.append(f"{c.case.name}: {f.text}")
    return scale, stroke, fixed


def size_oleo_design(aircraft: Aircraft, base: Design, gears: Sequence[str] = ("main", "nose"),
                     targets: GearSizingTargets = GearSizingTargets(), settings: CertifySettings = CertifySettings(),
                     *, rounds: int = LANDING_ROUNDS,
                     progress: Callable[[str], None] | None = None) -> OleoDesignSizing:
    """Size ``gears`` of ``base`` on their drop tests, then again until every landing case passes.

    Parameters
    ----------
    aircraft : Aircraft
        With ``landing_mass``, ``takeoff_mass``, ``cg_height`` (the nose gear's drop) and ``[limits]``.
    base : Design
        The design whose other strut and actuator the sized design keeps.
    gears : sequence of {"main", "nose"}, optional
        The gears to size.
    targets : GearSizingTargets, optional
        The drop sizing's targets; its ``load_margin`` is also the margin below a landing limit that
        a lowered design load aims at.
    settings : CertifySettings, optional
        How the landing cases are flown.
    rounds : int, optional
        Most rounds of drop sizing and landing cases.
    progress : callable, optional
        Called with a line of text at each step.

    Returns
    -------
    OleoDesignSizing
        ``passed`` False where the cases still fail after ``rounds`` rounds, or fail in a way no
        adjustment reaches; ``failures`` says how.

    Raises
    ------
    SizingError
        Where a gear's drop sizing finds no strut.
    ConfigError
        For an aircraft the drop test or the landing cases refuse.
    """
    from activegear.certify.run import certify

    say = progress or (lambda _text: None)
    limits = required_limits(aircraft)
    load = {g: gear_design_load(aircraft, g, targets) for g in gears}
    margin = {g: targets.stroke_margin for g in gears}
    history = []
    for k in range(rounds):
        sized = {}
        for g in gears:
            say(f"round {k + 1}: sizing the {g} gear on its drop tests (design load {load[g] / 1e3:.1f} kN) ...")
            sized[g] = size_oleo_gear(aircraft, g, replace(targets, stroke_margin=margin[g]), design_load=load[g])
        design = replace(base, **{g: z.strut for g, z in sized.items()})
        say(f"round {k + 1}: flying the landing cases ...")
        result = certify(installed(aircraft, design, gears), design, settings)
        cases = result.designs[0].cases
        texts = [f"{c.case.name}: {f.text}" for c in cases for f in c.failures]
        history.append({"design_load": dict(load), "stroke_margin": dict(margin), "failures": texts,
                        "load_factor_peak": max(c.load_factor_peak for c in cases if not c.case.reserve)})
        scale, stroke, fixed = _adjustments(result, limits, gears, targets.load_margin)
        if not texts:
            message = f"every landing case passes after {k + 1} round{'s' if k else ''}"
            break
        if fixed:
            message = ("the landing cases fail in a way resizing the " + " and ".join(gears) + " gear cannot "
                       "reach: " + "; ".join(fixed))
            break
        message = f"{len(texts)} landing-case failure{'s' if len(texts) > 1 else ''} left after {rounds} rounds"
        for g, f in scale.items():
            load[g] *= f
        for g in stroke:
            margin[g] += STROKE_MARGIN_STEP
    available = limits.stroke.as_tuple()
    longer = {g: (sized[g].strut.stroke, min(available[i] for i in GEAR_TYPES[g])) for g in gears
              if sized[g].strut.stroke > min(available[i] for i in GEAR_TYPES[g])}
    return OleoDesignSizing(design, sized, result, history, longer, message)
