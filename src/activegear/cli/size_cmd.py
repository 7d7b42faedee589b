"""``activegear size``: a passive oleo gear sized on its simulated drop tests, written as a design file and a report."""

from __future__ import annotations

from pathlib import Path

import click

from activegear.cli import _exit
from activegear.cli._console import err, out


@click.command("size")
@click.option("--aircraft", default="a320-oleo", show_default=True,
              help="Aircraft preset or TOML file: drop weights (landing_mass, cg_height), wheels, tyres, [limits].")
@click.option("--gear", type=click.Choice(["both", "main", "nose"]), default="both", show_default=True,
              help="The gear to size; the other keeps --design's strut.")
@click.option("--design", default="oleo", show_default=True,
              help="Design preset or TOML file whose other strut and actuator the sized design keeps.")
@click.option("--efficiency", type=float, default=0.85, show_default=True,
              help="Target shock-absorber efficiency in the 10 ft/s drop.")
@click.option("--name", default="sized", show_default=True, help="Name of the sized design.")
@click.option("--out", "out_dir", type=click.Path(path_type=Path), required=True,
              help="Write design.toml, sizing.md, sizing.json, pin.csv, load_stroke.png and pressures_pin.png here.")
def size(aircraft, gear, design, efficiency, name, out_dir):
    """Size a passive oleo-pneumatic gear for an aircraft on the simulated drop tests and landing cases.

    Stroke, gas preload and volume from the pressure ratios 1 : 4 : 12 (static
    equilibrium isothermal, the impact polytropic), a metering pin tuned on the
    simulated 10 ft/s drop and the constant and rebound orifices, iterated on the drop
    tests of the former §25.725 until the 10 ft/s drop stays within the design load
    and the 12 ft/s reserve-energy drop does not bottom; then the landing cases of
    `activegear certify` are flown with the sized struts and, while one fails, the
    gears are sized again at a lower design load (or a longer stroke). Exit 1 if a
    target (design load, reserve energy, efficiency, a landing case) does not hold;
    the files are written either way.
    """
    import dataclasses
    import math

    from activegear.certify import design_sizing
    from activegear.certify.sizing import GearSizingTargets, SizingError
    from activegear.cli._inputs import load_aircraft, load_design
    from activegear.config.load import dumps
    from activegear.errors import ConfigError, Violation
    from activegear.files import prepare_output_dir
    from activegear.report.sizing import write_sizing

    if not (math.isfinite(efficiency) and 0.0 < efficiency < 1.0):
        raise ConfigError(Violation.of_argument("efficiency", efficiency, "must be in (0, 1)",
                                                "{path} = {value:g}: {expected}"))
    ac, base = load_aircraft(aircraft), load_design(design)
    prepare_output_dir(out_dir)
    gears = ("main", "nose") if gear == "both" else (gear,)
    try:
        result = design_sizing.size_oleo_design(ac, base, gears, GearSizingTargets(efficiency=efficiency),
                                                progress=err.print)
    except SizingError as exc:
        err.print(f"error: {exc}")
        raise click.exceptions.Exit(_exit.FAILED) from None
    sizings = result.gears
    sized = dataclasses.replace(result.design, name=name, description=(
        f"Passive oleo struts sized by activegear size for {ac.name}: {', '.join(sizings)} on the simulated drop "
        f"tests (design load, 12 ft/s reserve energy, target efficiency {efficiency:g}) and the landing cases of "
        f"activegear certify; see sizing.md."))
    pins = []
    for g, z in sizings.items():
        if z.pin_used:
            pins.append(f"# {g}: its metering_pin, tuned on the simulated 10 ft/s drop (pin.csv)")
            continue
        pins.append(f"# {g}: constant orifice; the ideal flat-topped 10 ft/s drop's pin (stroke, area), not used:")
        pairs = [f"{s:.4g} m: {a:.4g} m²" for s, a in zip(z.pin_stroke, z.pin_area)]
        pins += [f"#   {g}: " + ", ".join(pairs[k:k + 5]) for k in range(0, len(pairs), 5)]
    text = "\n".join(["# Sized by `activegear size` (activegear.certify.design_sizing.size_oleo_design); report: "
                      "sizing.md.", *pins, ""]) + dumps(design=sized)
    paths = write_sizing(result, ac.name, text, out_dir)
    _print_wrapped(f"wrote {out_dir}: " + ", ".join(p.name for p in paths), err)
    for line in summary(result):
        _print_wrapped(line)
    if not result.holds:
        raise click.exceptions.Exit(_exit.FAILED)


def summary(result) -> list[str]:
    """The lines ``activegear size`` prints: each gear's sizing, its failed checks, then the landing cases."""
    from activegear.report.sizing import CHECKS

    lines = []
    for g, z in result.gears.items():
        r, reserve = z.drops["10 ft/s"], z.drops["12 ft/s"]
        lines += [f"{g}: stroke {z.strut.stroke:.4f} m, static stroke {z.static_stroke:.4f} m, "
                  f"{'metering pin' if z.pin_used else 'constant orifice'}",
                  f"  10 ft/s drop: peak {r.strut_force_peak / 1e3:.1f} kN of {z.design_load / 1e3:.1f} kN, "
                  f"efficiency {r.efficiency:.3f}",
                  f"  12 ft/s drop: stroke {reserve.stroke_max:.4f} m"]
        lines += [f"  fails: {text}" for key, text in CHECKS.items() if not z.checks[key]]
    cases = result.certification.designs[0].cases
    n = result.rounds[-1]["load_factor_peak"]
    limit = result.certification.limits.limit_load_factor
    rounds = len(result.rounds)
    lines.append(f"landing cases: {sum(c.passed for c in cases)} of {len(cases)} pass, load factor {n:.3g} "
                 f"(limit {limit:g}), {rounds} round{'s' if rounds > 1 else ''}")
    lines += [f"  fails: {text}" for text in result.failures]
    if not result.passed:
        lines.append(f"  {result.message}")
    for g, (stroke, available) in result.longer_than_available.items():
        lines.append(f"  note: {g} stroke {stroke:.4f} m > [limits.stroke] {available:.4f} m (flown with the "
                     f"sized stroke available)")
    return lines


def _print_wrapped(line: str, console=out) -> None:
    """One line wrapped at ``console``'s width (stdout by default), continuation lines indented."""
    import textwrap

    indent = " " * (len(line) - len(line.lstrip()) + 2)
    for part in textwrap.wrap(line, width=max(console.width, 40), subsequent_indent=indent, break_on_hyphens=False):
        console.print(part)
