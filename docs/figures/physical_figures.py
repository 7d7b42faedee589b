"""Regenerate the figures of docs/physical-model.md:  python docs/figures/physical_figures.py"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from activegear import load_aircraft, load_design, load_scenario, simulate
from activegear.constants import ATMOSPHERIC_PRESSURE
from activegear.model.laws import gas_force, on_arrays
from activegear.report.figures import pyplot, save_figure

HERE = Path(__file__).parent


def oleo_load_stroke():
    plt = pyplot()
    ac = load_aircraft("a320-oleo")
    designs = [load_design("oleo"), load_design("oleo-ba2")]
    sc = dataclasses.replace(load_scenario("three-point"), model="physical", sink_speed=3.05, duration=1.0)
    resp = simulate(ac, sc, designs, output_rate=1000.0)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, gear, strut in ((axes[0], "left", designs[0].main), (axes[1], "nose", designs[0].nose)):
        o = strut.oleo
        s = np.linspace(0.0, strut.stroke, 200)
        ax.plot(s, on_arrays(gas_force)(s, o.piston_area, o.gas_pressure, o.gas_volume, o.polytropic_index, ATMOSPHERIC_PRESSURE) / 1e3, "k--",
                lw=1.2, label="static: gas law")
        first = resp.t <= 0.45
        for i, d in enumerate(designs):
            ax.plot(resp.channel(f"suspension_travel_{gear}")[i][first],
                    resp.channel(f"suspension_force_{gear}")[i][first] / 1e3, lw=1.3,
                    label=f"{d.name}, 3.05 m/s landing")
        ax.axvline(strut.stroke, color="grey", lw=0.8)
        ax.text(strut.stroke, ax.get_ylim()[1] * 0.95, " stroke", color="grey", fontsize=8, va="top")
        ax.set_xlabel(f"{'main' if gear == 'left' else 'nose'} strut stroke [m]")
        ax.set_ylabel("strut force [kN]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle("a320-oleo: load–stroke curves of the oleo struts (first 0.45 s of a level landing)")
    fig.tight_layout()
    save_figure(fig, HERE / "oleo_load_stroke.png")


def spin_up_spring_back():
    """The main gear's and the nose gear's ground loads, wheel rim speed and fore-aft deflection at two forward
    speeds (a320-oleo, oleo preset, level landing at 3 m/s)."""
    plt = pyplot()
    ac, design = load_aircraft("a320-oleo"), load_design("oleo")
    fig, axes = plt.subplots(3, 2, figsize=(11, 8.4), sharex=True)
    for col, gear in enumerate(("left", "nose")):
        i = ("nose", "left", "right").index(gear)
        r = ac.rolling_radius.as_tuple()[i]
        for speed, style in ((60.0, "--"), (75.0, "-")):
            sc = dataclasses.replace(load_scenario("three-point"), model="physical", duration=0.5, forward_speed=speed)
            resp = simulate(ac, sc, design, sample_rate=10000.0, output_rate=10000.0)
            t = resp.t * 1e3
            ax = axes[0, col]
            ax.plot(t, resp.channel(f"vertical_force_{gear}")[0] / 1e3, "k" + style, lw=1.1, label=f"vertical, {speed:g} m/s")
            ax.plot(t, resp.channel(f"drag_force_{gear}")[0] / 1e3, "C3" + style, lw=1.3, label=f"drag (aft +), {speed:g} m/s")
            axes[1, col].plot(t, resp.channel(f"wheel_speed_{gear}")[0] * r / speed, "C0" + style, lw=1.3,
                              label=f"{speed:g} m/s")
            axes[2, col].plot(t, resp.channel(f"fore_aft_deflection_{gear}")[0] * 1e3, "C2" + style, lw=1.3,
                              label=f"{speed:g} m/s")
        # the same landing without friction: the drag's pitching moment moves the vertical loads
        free = simulate(ac, dataclasses.replace(sc, tyre_friction=0.0), design, sample_rate=10000.0,
                        output_rate=10000.0)
        axes[0, col].plot(free.t * 1e3, free.channel(f"vertical_force_{gear}")[0] / 1e3, color="0.6", lw=1.0,
                          label="vertical, no friction (any speed)")
        name = "left main" if gear == "left" else "nose"
        axes[0, col].set_title(f"{name} gear")
        axes[0, col].set_ylabel("ground load [kN]")
        axes[1, col].set_ylabel("rim speed ω·r / forward speed")
        axes[2, col].set_ylabel("axle fore-aft deflection, aft + [mm]")
        axes[2, col].set_xlabel("time from touchdown [ms]")
        axes[0, col].axhline(0.0, color="grey", lw=0.6)
        axes[2, col].axhline(0.0, color="grey", lw=0.6)
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[1, 0].legend(fontsize=8, loc="lower right")
    fig.suptitle("a320-oleo, oleo preset, level landing at 3 m/s: wheel spin-up and spring-back")
    fig.tight_layout()
    save_figure(fig, HERE / "spin_up_spring_back.png")


if __name__ == "__main__":
    oleo_load_stroke()
    spin_up_spring_back()
