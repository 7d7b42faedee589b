"""The report of ``activegear size``: the sized struts' load–stroke curves, gas pressures, metering pin and checks.

Renders :class:`~activegear.certify.sizing.OleoGearSizing` results; it runs nothing.
"""

from __future__ import annotations

import math

import json
from pathlib import Path

import numpy as np

from activegear.constants import ATMOSPHERIC_PRESSURE
from activegear.files import atomic_write_text, json_safe, prepare_output_dir
from activegear.model.laws import gas_force, on_arrays
from activegear.render.figures import pyplot, save_figure

#: the checks' headings
CHECKS = {"design_load": "10 ft/s: peak strut force and ground reaction within the design load",
          "reserve": "12 ft/s (reserve energy): no bottoming, the stroke margin kept",
          "efficiency": "10 ft/s: efficiency at least the target"}


def _gas(sizing, stroke, index):
    o = sizing.strut.oleo
    return on_arrays(gas_force)(stroke, o.piston_area, o.gas_pressure, o.gas_volume, index, ATMOSPHERIC_PRESSURE)


def load_stroke_figure(sizings: dict):
    """Strut force against stroke in the 6, 10 and 12 ft/s drops of each sized gear, with its gas spring."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(sizings), figsize=(5.5 * len(sizings), 4.2), squeeze=False)
    for ax, (gear, z) in zip(axes[0], sizings.items()):
        for label, r in z.drops.items():
            s, f = r.response.channel("suspension_travel_nose")[0], r.response.channel("suspension_force_nose")[0]
            k = int(np.argmax(s)) + 1
            ax.plot(s[:k], f[:k] / 1e3, lw=1.3, label=f"{label}: η = {r.efficiency:.2f}")
        grid = np.linspace(0.0, z.strut.stroke, 200)
        ax.plot(grid, _gas(z, grid, z.targets.impact_index) / 1e3, "k--", lw=0.9, label="gas, polytropic (impact)")
        ax.plot(grid, _gas(z, grid, z.targets.static_index) / 1e3, "k:", lw=0.9, label="gas, isothermal (static)")
        ax.axhline(z.design_load / 1e3, color="r", lw=0.9, label="design load")
        ax.axvline(z.strut.stroke, color="grey", lw=0.9)
        ax.set(xlabel="stroke [m]", ylabel="strut force [kN]", title=f"{gear} gear, stroke {z.strut.stroke:.3f} m",
               ylim=(0, 1.1 * max(z.design_load, *(r.strut_force_peak for r in z.drops.values())) / 1e3))
        ax.legend(fontsize=8, loc="upper left")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def pin_figure(sizings: dict):
    """Gas pressure against stroke, and the metering pin's orifice area beside the constant orifice."""
    plt = pyplot()
    fig, axes = plt.subplots(2, len(sizings), figsize=(5.5 * len(sizings), 6.5), squeeze=False)
    for j, (gear, z) in enumerate(sizings.items()):
        o = z.strut.oleo
        grid = np.linspace(0.0, z.strut.stroke, 200)
        for index, style, label in ((z.targets.static_index, ":", "isothermal (static)"),
                                    (z.targets.impact_index, "--", "polytropic (impact)")):
            axes[0, j].plot(grid, (_gas(z, grid, index) / o.piston_area + ATMOSPHERIC_PRESSURE) / 1e6, "k" + style,
                            label=label)
        axes[0, j].plot([0, z.static_stroke, z.strut.stroke],
                        np.array([z.extended_pressure, z.static_pressure, z.compressed_pressure]) / 1e6, "o",
                        color="C3", label="1 : 4 : 12 (extended, static, full stroke)")
        axes[0, j].set(xlabel="stroke [m]", ylabel="gas pressure [MPa]", title=f"{gear} gear")
        axes[0, j].legend(fontsize=8)
        if z.pin_used:
            axes[1, j].plot(z.pin_stroke, z.pin_area * 1e6, "o-", color="C0",
                            label="metering pin (in the strut, tuned on the simulated drop)")
        axes[1, j].plot(z.ideal["pin_stroke"], z.ideal["pin_area"] * 1e6, "s:", color="C4", ms=3,
                        label="pin of the ideal flat-topped drop" + ("" if z.pin_used else " (not used)"))
        axes[1, j].axhline(o.orifice_area * 1e6, color="C1",
                           label="constant orifice" + (" (replaced by the pin)" if z.pin_used else " (simulated)"))
        axes[1, j].axhline(o.rebound_orifice_area * 1e6, color="C2", ls="--", label="rebound orifice")
        # headroom above the largest area for the legend
        top = max(z.pin_area.max(), z.ideal["pin_area"].max(), o.orifice_area) * 1e6
        axes[1, j].set(xlabel="stroke [m]", ylabel="orifice area [mm²]", ylim=(0, 1.45 * top))
        axes[1, j].legend(fontsize=8, loc="upper right")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _row(cells):
    return "| " + " | ".join(str(c) for c in cells) + " |"


def sizing_markdown(sizings: dict, aircraft_name: str, landing: list[str] = ()) -> str:
    """The report's Markdown: assumptions, sized values, drops at 6, 10 and 12 ft/s, checks, iterations, pin,
    then the lines ``landing`` (:func:`landing_markdown`) and the figures."""
    first = next(iter(sizings.values()))
    lines = [f"# Oleo gear sizing: {aircraft_name}", "",
             "Sized by `activegear size` (`activegear.certify.design_sizing.size_oleo_design`, each gear by "
             "`activegear.certify.sizing.size_oleo_gear`) on the simulated drop tests "
             "of the former §25.725 (drop weights of §25.725(b), lift equal to the dropped weight), then on the "
             "landing cases (below). Static equilibrium isothermal, the impact polytropic (Currey, *Aircraft Landing Gear Design: Principles and "
             "Practices*, ch. 5).", "", "## Assumed values", "", _row(["value", "assumed"]), _row(["---", "---"])]
    lines += [_row([k, f"{v:g}"]) for k, v in first.assumed.items()]
    lines += ["", "## Sized struts", "", _row(["", *sizings]), _row(["---"] * (len(sizings) + 1))]
    values = {
        "drop weight W [kN]": lambda z: f"{z.drop_weight / 1e3:.1f}",
        "design load [kN]": lambda z: f"{z.design_load / 1e3:.1f}",
        "stroke [m]": lambda z: f"{z.strut.stroke:.4f}",
        "static stroke, isothermal [m]": lambda z: f"{z.static_stroke:.4f}",
        "piston area [m²]": lambda z: f"{z.strut.oleo.piston_area:.5g}",
        "gas pressure extended / static / full stroke [MPa]":
            lambda z: f"{z.extended_pressure / 1e6:.3g} / {z.static_pressure / 1e6:.3g} / "
                      f"{z.compressed_pressure / 1e6:.3g}",
        "gas volume at full extension [m³]": lambda z: f"{z.strut.oleo.gas_volume:.5g}",
        "orifice area, constant [mm²]": lambda z: f"{z.strut.oleo.orifice_area * 1e6:.4g}",
        "metering pin in the strut": lambda z: "yes" if z.pin_used else "no",
        "10 ft/s with the constant orifice: peak strut force / reaction [kN], efficiency":
            lambda z: f"{z.constant_orifice.strut_force_peak / 1e3:.1f} / {z.constant_orifice.reaction_peak / 1e3:.1f}, "
                      f"{z.constant_orifice.efficiency:.3f}",
        "rebound orifice area [mm²]": lambda z: f"{z.strut.oleo.rebound_orifice_area * 1e6:.4g}",
        "ideal flat-topped 10 ft/s drop: stroke used [m]": lambda z: f"{z.ideal['stroke_used']:.4f}",
    }
    lines += [_row([k, *(f(z) for z in sizings.values())]) for k, f in values.items()]
    lines += ["", "## Drop tests of the sized struts", "",
              _row(["gear", "drop", "peak strut force [kN]", "peak reaction [kN]", "stroke [m]", "efficiency",
                    "bottomed"]), _row(["---"] * 7)]
    for gear, z in sizings.items():
        lines += [_row([gear, label, f"{r.strut_force_peak / 1e3:.1f}", f"{r.reaction_peak / 1e3:.1f}",
                        f"{r.stroke_max:.4f}", f"{r.efficiency:.3f}", "yes" if r.bottomed else "no"])
                  for label, r in z.drops.items()]
    lines += ["", "Efficiency over the first compression stroke, ∫F ds/(F_max·(s_max − s_touchdown)).", "",
              "## Checks", ""]
    for gear, z in sizings.items():
        lines += [f"- {gear}: {text}: **{'holds' if z.checks[key] else 'fails'}**" for key, text in CHECKS.items()]
    lines += ["", "## Iterations", "", _row(["gear", "stroke [m]", "orifice [mm²]", "10 ft/s peak [kN]",
                                             "10 ft/s efficiency", "12 ft/s stroke [m]", "12 ft/s bottomed"]),
              _row(["---"] * 7)]
    for gear, z in sizings.items():
        lines += [_row([gear, f"{h['stroke']:.4f}", *(("—",) * 5 if math.isnan(h["orifice_area"]) else (
            f"{h['orifice_area'] * 1e6:.4g}", f"{h['strut_force_peak'] / 1e3:.1f}", f"{h['efficiency']:.3f}",
            f"{h['reserve_stroke']:.4f}", "yes" if h["reserve_bottomed"] else "no"))]) for h in z.history]
    lines += ["", "—: no orifice area tried holds the 10 ft/s drop within the design load without bottoming at this "
              "stroke; the next iteration lengthens it by 4 %."]
    lines += ["", "## Metering pin", "",
              "Orifice area against stroke. It starts from the closure-rate history of the drop with the constant "
              "orifice and is flattened on the simulated 10 ft/s drop at target loads below the design load (the "
              "ground reaction runs above the strut force by the wheel's inertia); the most efficient pin whose "
              "peak strut force and reaction stay within the design load (less the load margin) and whose 12 ft/s "
              "drop keeps the stroke margin is kept, and the strut uses it where it beats the constant orifice. "
              "Where it does not, the table is the ideal flat-topped drop's pin, not used. `pin.csv` holds it.", "",
              _row(["gear", "target load [kN]", "10 ft/s peak strut force [kN]", "peak reaction [kN]",
                    "efficiency"]), _row(["---"] * 5)]
    for gear, z in sizings.items():
        lines += [_row([gear, f"{h['load'] / 1e3:.1f}", *((f"{h['strut_force_peak'] / 1e3:.1f}",
                                                           f"{h['reaction_peak'] / 1e3:.1f}", f"{h['efficiency']:.3f}")
                                                          if "efficiency" in h else ("—",) * 3)])
                  for h in z.pin_history]
    lines += ["", "Each target load's last pass.", "",
              _row(["gear", "stroke [m]", "area [mm²]", "in the strut"]), _row(["---"] * 4)]
    for gear, z in sizings.items():
        lines += [_row([gear, f"{s:.4f}", f"{a * 1e6:.4g}", "yes" if z.pin_used else "no"])
                  for s, a in zip(z.pin_stroke, z.pin_area)]
    lines += ["", *landing, "![load–stroke](load_stroke.png)", "", "![pressures and pin](pressures_pin.png)", ""]
    return "\n".join(lines)


def landing_markdown(result) -> list[str]:
    """The report's section on the landing cases of an :class:`~activegear.certify.design_sizing.OleoDesignSizing`."""
    gears = list(result.gears)
    lines = ["## Landing cases", "",
             "The sized struts flown in every landing case of `activegear certify`, with their strokes as the "
             "available strokes; while a case fails, the gears are sized again on their drop tests at a lower "
             "design load (the load factor or a gear's load too high) or with a longer stroke (a gear bottomed), "
             "`activegear.certify.design_sizing`.", "",
             _row(["round", *(f"{g} design load [kN]" for g in gears), *(f"{g} stroke margin" for g in gears),
                   "load factor", "failures"]), _row(["---"] * (3 + 2 * len(gears)))]
    for k, h in enumerate(result.rounds, 1):
        lines.append(_row([k, *(f"{h['design_load'][g] / 1e3:.1f}" for g in gears),
                           *(f"{h['stroke_margin'][g]:.2f}" for g in gears), f"{h['load_factor_peak']:.3f}",
                           "; ".join(h["failures"]) or "none"]))
    lines += ["", _row(["case", "load factor", "strut load nose / left / right [kN]",
                        "stroke nose / left / right [m]", "efficiency nose / left / right", "result"]),
              _row(["---"] * 6)]
    for c in result.certification.designs[0].cases:
        lines.append(_row([c.case.name, f"{c.load_factor_peak:.3f}",
                           " / ".join(f"{f / 1e3:.1f}" for f in c.strut_force_peak),
                           " / ".join(f"{x:.3f}" for x in c.stroke_max),
                           " / ".join("—" if math.isnan(e) else f"{e:.2f}" for e in c.efficiency),
                           "pass" if c.passed else "FAIL: " + "; ".join(f.text for f in c.failures)]))
    lines += ["", f"Limit load factor {result.certification.limits.limit_load_factor:g}."]
    for g, (stroke, available) in result.longer_than_available.items():
        lines.append(f"The {g} stroke, {stroke:.4f} m, exceeds the aircraft's `[limits.stroke]` "
                     f"({available:.4f} m): the aircraft file's available stroke should follow the sized gear.")
    return lines + [""]


def write_sizing(result, aircraft_name: str, design_toml: str, out_dir) -> list[Path]:
    """Write design.toml, sizing.md, sizing.json, pin.csv, load_stroke.png and pressures_pin.png (atomically).

    ``result`` is an :class:`~activegear.certify.design_sizing.OleoDesignSizing`.
    """
    sizings = result.gears
    out = prepare_output_dir(out_dir)
    paths = [out / n for n in ("design.toml", "sizing.md", "sizing.json", "pin.csv", "load_stroke.png",
                               "pressures_pin.png")]
    atomic_write_text(paths[0], design_toml)
    atomic_write_text(paths[1], sizing_markdown(sizings, aircraft_name, landing_markdown(result)))
    doc = {gear: {"holds": z.holds, "checks": z.checks, "stroke": z.strut.stroke, "static_stroke": z.static_stroke,
                  "design_load": z.design_load, "drop_weight": z.drop_weight,
                  "drops": {k: {f: v for f, v in r.to_dict().items() if f != "failures"} for k, r in z.drops.items()},
                  "pin": {"stroke": z.pin_stroke.tolist(), "area": z.pin_area.tolist(), "used": z.pin_used},
                  "history": z.history, "pin_history": z.pin_history,
                  "constant_orifice": {f: v for f, v in z.constant_orifice.to_dict().items() if f != "failures"}}
           for gear, z in sizings.items()}
    doc["landing_cases"] = {"pass": result.passed, "rounds": result.rounds,
                            "longer_than_available": {g: {"stroke": s, "available": a}
                                                      for g, (s, a) in result.longer_than_available.items()},
                            "cases": result.certification.designs[0].to_dict()["cases"]}
    atomic_write_text(paths[2], json.dumps(json_safe(doc), indent=2, allow_nan=False) + "\n")
    pin = ["gear,stroke [m],orifice area [m2]"] + [f"{g},{s:.6g},{a:.6g}" for g, z in sizings.items()
                                                  for s, a in zip(z.pin_stroke, z.pin_area)]
    atomic_write_text(paths[3], "\n".join(pin) + "\n")
    save_figure(load_stroke_figure(sizings), paths[4])
    save_figure(pin_figure(sizings), paths[5])
    return paths
