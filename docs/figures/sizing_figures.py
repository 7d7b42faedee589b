"""Regenerate the figures and numbers of docs/sizing.md:  python docs/figures/sizing_figures.py [textbook.toml]

The sized struts come from ``size_oleo_design`` on the a320-oleo aircraft (drop tests, then landing cases; it
prints the landing-case table of docs/sizing.md); the comparison is with the textbook
sizing of ``activegear.model.oleo.size_oleo_struts`` (the oleo preset before it was sized on the drop tests),
built here from the same aircraft.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from activegear import load_aircraft
from activegear.certify.droptest import drop_test
from activegear.certify.design_sizing import size_oleo_design
from activegear.certify.sizing import REPORT_SPEEDS
from activegear.config import load_design
from activegear.config.schema import Design
from activegear.model.oleo import size_oleo_struts
from activegear.render.figures import pyplot, save_figure
from activegear.report.sizing import landing_markdown, load_stroke_figure, pin_figure

HERE = Path(__file__).parent


def main() -> None:
    ac = load_aircraft("a320-oleo")
    result = size_oleo_design(ac, load_design("oleo"))
    print("\n".join(landing_markdown(result)))
    sized = result.gears
    save_figure(load_stroke_figure(sized), HERE / "sizing_load_stroke.png")
    save_figure(pin_figure(sized), HERE / "sizing_pressures_pin.png")
    nose, main = size_oleo_struts(ac)
    textbook = Design(name="textbook", nose=nose, main=main)
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    print("| gear | sizing | stroke [m] | drop | peak strut force [kN] | peak reaction [kN] | stroke used [m] | "
          "efficiency | bottomed |")
    for ax, gear in zip(axes, ("main", "nose")):
        new = Design(name="sized", nose=sized[gear].strut, main=sized[gear].strut)
        for design, style in ((textbook, "--"), (new, "-")):
            for k, (label, v) in enumerate(REPORT_SPEEDS.items()):
                r = drop_test(ac, design, gear, sink_speed=v, duration=1.5,
                              case="reserve" if label == "12 ft/s" else "limit")
                s, f = (r.response.channel(c)[0] for c in ("suspension_travel_nose", "suspension_force_nose"))
                end = int(np.argmax(s)) + 1
                ax.plot(s[:end], f[:end] / 1e3, style, color=f"C{k}", lw=1.2,
                        label=f"{design.name}, {label}: η = {r.efficiency:.2f}")
                print(f"| {gear} | {design.name} | {design.gear(1 if gear == 'main' else 0).stroke:.4f} | {label} | "
                      f"{r.strut_force_peak / 1e3:.1f} | {r.reaction_peak / 1e3:.1f} | {r.stroke_max:.4f} | "
                      f"{r.efficiency:.3f} | {'yes' if r.bottomed else 'no'} |")
        ax.axhline(sized[gear].design_load / 1e3, color="r", lw=0.9, label="design load")
        ax.set(xlabel="stroke [m]", ylabel="strut force [kN]", title=f"{gear} gear: textbook (dashed) and sized")
        ax.legend(fontsize=7, ncol=2, loc="lower right")
        ax.set_ylim(0, 1.45 * sized[gear].design_load / 1e3)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, HERE / "sizing_textbook_comparison.png")


if __name__ == "__main__":
    main()
