"""Figures of a written report: the pyplot module (Agg backend) and figures saved atomically.

matplotlib is imported inside the functions so that importing activegear stays
fast and needs no display.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from activegear.files import atomic_path


def pyplot():
    """matplotlib's pyplot on the Agg backend, with reproducible SVG ids.

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "activegear"  # reproducible SVG ids
    return plt


_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _decade(value: float, _position=None) -> str:
    """``10⁻³`` for a power of ten, the number itself otherwise."""
    if not value > 0.0:
        return ""
    exponent = math.log10(value)
    if abs(exponent - round(exponent)) > 1e-9:
        return f"{value:g}"
    return "10" + str(round(exponent)).translate(_SUPERSCRIPTS)


def log_axis(axis) -> None:
    """Label a log axis's decades as ``10⁻³`` in plain text and its minor ticks not at all.

    matplotlib's default labels are math text, whose parser takes a sixth of a report's
    drawing time; these read the same.

    Parameters
    ----------
    axis : matplotlib.axis.Axis
        E.g. ``ax.yaxis`` of an axes with a log scale.
    """
    from matplotlib.ticker import FuncFormatter, NullFormatter

    axis.set_major_formatter(FuncFormatter(_decade))
    axis.set_minor_formatter(NullFormatter())


def save_figure(fig, path: str | os.PathLike, *, dpi: int = 120) -> None:
    """Save ``fig`` atomically and close it; the format follows the suffix (png, svg, pdf).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path
        File to write (replaced only once it is complete).
    dpi : int, optional
        Resolution of raster formats [dots per inch].
    """
    fmt = os.path.splitext(str(path))[1].lstrip(".") or "png"
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi)
    pyplot().close(fig)


def save_png_svg(fig, stem: Path, dpi: int) -> tuple[Path, Path]:
    """Write ``stem.png`` and ``stem.svg`` atomically, without dates or software stamps, and close the figure.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    stem : Path
        File name without its suffix.
    dpi : int
        Resolution of the PNG [dots per inch].

    Returns
    -------
    png, svg : Path
        The two files written.
    """
    plt = pyplot()
    paths = []
    try:
        for ext in ("png", "svg"):
            path = stem.with_suffix(f".{ext}")
            meta = {"Date": None} if ext == "svg" else {"Software": None}
            with atomic_path(path) as tmp:
                fig.savefig(tmp, format=ext, dpi=dpi, metadata=meta)
            paths.append(path)
    finally:
        plt.close(fig)
    return paths[0], paths[1]


@dataclass
class FigureFile:
    """A written figure: its number in the paper (or None), caption and files.

    Attributes
    ----------
    key : str
        File stem, e.g. ``"fig07_level_bounce_displacement"``.
    number : int or None
        The figure's number in the paper; None for a figure of ours.
    caption : str
    png, svg : Path
        The files written by :func:`save_png_svg`.
    """

    key: str
    number: int | None
    caption: str
    png: Path
    svg: Path
