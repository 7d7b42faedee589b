"""The report's figures (paper Figs 5, 7–24 and the readings figure) as PNG and SVG."""

from __future__ import annotations

import math

import numpy as np

from activegear.files import prepare_output_dir
from activegear.pipeline import paper
from activegear.pipeline.reproduction import BA_KEYS, LABELS, ReproductionResult, StudyProgress
from activegear.render.figures import FigureFile, log_axis, pyplot, save_png_svg
from activegear.signals.channels import CHANNELS

#: figure number -> measure, for each landing
LEVEL_FIGS = dict(zip(range(7, 13), paper.SIX_MEASURES))
SENSITIVITY_FIGS = dict(zip(range(13, 19), paper.SIX_MEASURES))
TWO_POINT_FIGS = {20: "bounce_displacement", 21: "bounce_momentum"}
ONE_POINT_FIGS = {23: "bounce_displacement", 24: "bounce_momentum"}

_COLORS = {"passive": "#222222", "zn": "#d62728", "ba1_paper": "#1f77b4", "ba2_paper": "#2ca02c",
           "ba1_ours": "#9467bd", "ba2_ours": "#ff7f0e"}


def measure_figure(series, measure: str, title: str, *, max_frequency: float = 10.0):
    """One measure in time (left) and as power spectral density (right).

    Parameters
    ----------
    series : list of tuple
        ``(label, t [s], x, f [Hz], pxx, color, linestyle)`` per curve; ``x`` in the
        channel's SI unit, ``pxx`` in unit²/Hz.
    measure : str
        Channel name (for the axis labels and units).
    title : str
    max_frequency : float, optional
        Upper end of the PSD axis [Hz].

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot()
    ch = CHANNELS[measure]
    fig, (ax_t, ax_f) = plt.subplots(1, 2, figsize=(10.5, 3.9))
    for label, t, x, f, pxx, color, ls in series:
        ax_t.plot(t, x, color=color, ls=ls, lw=1.2, label=label)
        keep = (f > 0) & (f <= max_frequency)
        ax_f.semilogy(f[keep], np.maximum(pxx[keep], 1e-300), color=color, ls=ls, lw=1.2, label=label)
    ax_t.set_xlabel("time [s]")
    ax_t.set_ylabel(f"{ch.label} [{ch.unit}]")
    log_axis(ax_f.yaxis)
    ax_f.set_xlabel("frequency [Hz]")
    unit = f"({ch.unit})" if any(c in ch.unit for c in "·/") else ch.unit
    ax_f.set_ylabel(f"PSD of {ch.label.lower()} [{unit}²/Hz]")
    ax_t.set_title("time domain", fontsize=9)
    ax_f.set_title("frequency domain (PSD)", fontsize=9)
    ax_t.grid(alpha=0.3)
    ax_f.grid(alpha=0.3, which="both")
    handles, labels = ax_t.get_legend_handles_labels()
    fig.suptitle(title, fontsize=11)
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 4), fontsize=8, frameon=False)
    rows = math.ceil(len(labels) / 4)
    fig.tight_layout(rect=(0, 0.02 + 0.05 * rows, 1, 1))
    return fig


def _curves(resp, measure: str, keys, *, suffix: str = "", dashed_ours: bool = True, ls: str | None = None):
    x = resp.channel(measure)
    f, pxx = resp.psd(measure)
    index = {name: i for i, name in enumerate(resp.names)}
    out = []
    for k in keys:
        i = index[LABELS[k]]
        label = LABELS[k] + suffix + ("" if resp.success[i] else " (diverged)")
        style = ls or ("--" if (dashed_ours and k.endswith("_ours")) else "-")
        out.append((label, resp.t, x[i], f, pxx[i], _COLORS[k], style))
    return out


def build_figures(r: ReproductionResult, progress: StudyProgress, extra: dict | None = None) -> dict[str, FigureFile]:
    """Every figure of the report, saved as PNG and SVG in ``r.out_dir/figures``.

    Parameters
    ----------
    r : ReproductionResult
        With its recorded ``responses`` and ``reading_histories``.
    progress : StudyProgress
    extra : dict, optional
        More figures: key -> (caption, matplotlib Figure).

    Returns
    -------
    dict
        Key -> FigureFile, in the order written.
    """
    responses = r.responses
    fig_dir = r.out_dir / "figures"
    prepare_output_dir(fig_dir)  # also clears temporary files of a killed run
    figs: dict[str, FigureFile] = {}
    keys = list(r.designs)
    extra = extra or {}
    total = 1 + len(LEVEL_FIGS) + len(SENSITIVITY_FIGS) + len(TWO_POINT_FIGS) + len(ONE_POINT_FIGS) + 1 + len(extra)
    progress.task("figures", "figures (PNG + SVG)", total)

    def add(key, number, caption, fig):
        png, svg = save_png_svg(fig, fig_dir / key, r.settings.dpi)
        figs[key] = FigureFile(key, number, caption, png, svg)
        progress.update("figures", len(figs))

    from activegear.report.figures import convergence_figure

    hist = {"ITAE type 1 [SI·s²]": r.optimizations["type1"].result.history,
            "ITAE type 2 [N·s²]": r.optimizations["type2"].result.history}
    add("fig05_convergence", 5, "Fig. 5 — best objective against iteration of our two Bees-Algorithm runs "
        f"({r.settings.colony.evaluations_per_iteration} simulations per iteration).",
        convergence_figure(hist, title="Convergence of the Bees Algorithm (three-point landing)"))
    for number, m in LEVEL_FIGS.items():
        label = CHANNELS[m].label
        add(f"fig{number:02d}_level_{m}", number, f"Fig. {number} — {label.lower()}, level (three-point) landing.",
            measure_figure(_curves(responses["level"], m, keys), m, f"Fig. {number}: {label}, three-point landing"))
    for number, m in SENSITIVITY_FIGS.items():
        label = CHANNELS[m].label
        series = (_curves(responses["level"], m, BA_KEYS, ls="-")
                  + _curves(responses["sensitivity"], m, BA_KEYS, suffix=" +20 %", ls="--"))
        add(f"fig{number:02d}_sensitivity_{m}", number,
            f"Fig. {number} — {label.lower()}, level landing, nominal (solid) and +20 % sprung mass and sink "
            "speed (dashed), Bees-Algorithm designs.",
            measure_figure(series, m, f"Fig. {number}: {label}, sensitivity (+20 %)"))
    for land, numbers, name in (("two-point", TWO_POINT_FIGS, "two-point (tail-down)"),
                                ("one-point", ONE_POINT_FIGS, "one-point (one-wheel)")):
        for number, m in numbers.items():
            label = CHANNELS[m].label
            add(f"fig{number:02d}_{land.replace('-', '_')}_{m}", number,
                f"Fig. {number} — {label.lower()}, {name} landing ({r.chosen_reading.touchdown} reading).",
                measure_figure(_curves(responses[land], m, keys), m, f"Fig. {number}: {label}, {name} landing"))
    add("fig_readings", None, "Passive bounce displacement of the two- and one-point landings under each reading "
        "of the initial attitude (the investigation behind Tables 10–13).", _readings_figure(r))
    for key, (caption, fig) in extra.items():
        add(key, None, caption, fig)
    progress.done("figures")
    return figs


def _readings_figure(r: ReproductionResult):
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.2), sharey=False)
    styles = ["-", "--", ":", "-", "--", ":"]
    colors = ["#1f77b4", "#1f77b4", "#1f77b4", "#d62728", "#d62728", "#d62728"]
    for ax, (land, histories) in zip(axes, r.reading_histories.items()):
        for res, resp, ls, color in zip(r.readings, histories, styles, colors):
            ax.plot(resp.t, resp.channel("bounce_displacement")[0], ls=ls, color=color, lw=1.1,
                    label=res.reading.label.split(":")[0] if ":" in res.reading.label else res.reading.label)
        ax.set_title(f"{land} landing, passive", fontsize=9)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("Bounce displacement [m]")
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.suptitle("Readings of the initial attitude: passive bounce displacement", fontsize=11)
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.11, 1, 1))
    return fig
