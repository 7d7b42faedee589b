"""Figures of touchdown responses: time histories and power spectral densities; convergence.

matplotlib is imported inside the functions (Agg backend, :func:`activegear.render.figures.pyplot`)
so that importing activegear stays fast and needs no display; :func:`save_figure` writes one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from activegear.render.figures import log_axis, pyplot, save_figure
from activegear.signals.channels import CHANNELS

#: the paper's Figs 7–12
PAPER_CHANNELS = (
    "bounce_displacement", "bounce_momentum", "pitch_displacement",
    "pitch_momentum", "suspension_travel", "suspension_force",
)


#: SI units an axis shows with a prefix (kN, MN) rather than an offset or a power of ten
PREFIXED_UNITS = ("N", "N·s²", "W", "J", "Pa")


def engineering_scale(unit: str, values) -> tuple[float, str]:
    """The factor and the prefixed unit that an axis of ``values`` in ``unit`` is best drawn in.

    Parameters
    ----------
    unit : str
        The values' SI unit, e.g. ``"N"``.
    values : array_like
        Every value the axis shows (non-finite ones are ignored).

    Returns
    -------
    (float, str)
        Multiply the values by the factor: ``(1e-3, "kN")`` from 10 kN, ``(1e-6, "MN")``
        from 10 MN; ``(1.0, unit)`` for smaller values or a unit without prefixes.
    """
    v = np.abs(np.asarray(values, dtype=float))
    v = v[np.isfinite(v)]
    if unit not in PREFIXED_UNITS or not v.size:
        return 1.0, unit
    big = v.max()
    if big >= 1e7:
        return 1e-6, "M" + unit
    if big >= 1e4:
        return 1e-3, "k" + unit
    return 1.0, unit


def response_figure(responses, channels: Sequence[str] = PAPER_CHANNELS, *, title: str | None = None,
                    max_frequency: float = 10.0):
    """Figure with one row per channel: time history (left) and PSD (right) of every design.

    ``responses`` is a TouchdownResponse or a list of them (their designs are overlaid).
    Returns the matplotlib Figure.
    """
    plt = pyplot()
    if not isinstance(responses, (list, tuple)):
        responses = [responses]
    fig, axes = plt.subplots(len(channels), 2, figsize=(11, 2.3 * len(channels)), squeeze=False)
    for row, name in enumerate(channels):
        ch = CHANNELS[name]
        ax_t, ax_f = axes[row]
        for resp in responses:
            x = resp.channel(name)
            f, pxx = resp.psd(name)
            for i, label in enumerate(resp.names):
                if not resp.success[i]:
                    label = f"{label} (diverged)"
                ax_t.plot(resp.t, x[i], lw=1.1, label=label)
                keep = (f > 0) & (f <= max_frequency)
                ax_f.semilogy(f[keep], np.maximum(pxx[i][keep], 1e-300), lw=1.1, label=label)
        ax_t.set_ylabel(f"{ch.label}\n[{ch.unit}]", fontsize=8)
        log_axis(ax_f.yaxis)
        ax_f.set_ylabel(f"PSD [{ch.unit}²/Hz]", fontsize=8)
        ax_t.grid(alpha=0.3)
        ax_f.grid(alpha=0.3, which="both")
    axes[-1, 0].set_xlabel("time [s]")
    axes[-1, 1].set_xlabel("frequency [Hz]")
    axes[0, 0].legend(fontsize=8, loc="best")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def convergence_figure(histories: dict, *, title: str = "Convergence of the Bees Algorithm"):
    """Best cost against iteration, one panel per objective (paper Fig. 5).

    ``histories`` maps a label (the objective) to an optimizer :class:`History`.
    """
    import textwrap

    from matplotlib.ticker import MaxNLocator

    plt = pyplot()
    fig, axes = plt.subplots(1, len(histories), figsize=(5.2 * len(histories), 3.6), squeeze=False)
    for ax, (label, hist) in zip(axes[0], histories.items()):
        cost = np.asarray(hist.best_cost, dtype=float)
        it = np.asarray(hist.iteration)
        finite = np.isfinite(cost)
        unit = label[label.rindex("[") + 1:-1] if label.endswith("]") and "[" in label else ""
        factor, shown = engineering_scale(unit, cost[finite])  # kN·s², not an offset of 1e6
        ax.plot(it[finite], factor * cost[finite], marker="o", ms=2.5, lw=1.2)
        ax.set_xlabel("iteration")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.ticklabel_format(axis="y", useOffset=False)
        name = label[:label.rindex("[")].strip() if unit else label
        ax.set_ylabel(f"best cost [{shown}]" if unit else "best cost")
        ax.set_title("\n".join(textwrap.wrap(name, 46)), fontsize=10)  # a long objective wraps, never clips
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


#: save_figure is the one the CLI's and the docs' figures are written with
__all__ = ["PAPER_CHANNELS", "PREFIXED_UNITS", "convergence_figure", "engineering_scale", "pyplot", "response_figure",
           "save_figure"]
