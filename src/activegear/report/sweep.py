"""Results of a study (``activegear sweep``): summary tables, exceedance probabilities and figures.

Written into the study's folder, each file atomically:

- ``summary.json``: the study, per-design statistics of every measure and the
  exceedance probability of every ``[study.exceed]`` limit with its 95 % Wilson
  interval (per grid point too when the study has grids);
- ``summary.csv``, ``exceedance.csv``, ``report.md`` and ``report.html`` (self-contained, the
  figures embedded, like the other reports): the same as tables, each measure with its unit;
- ``figures/histograms.png``: the distribution of each limited measure per design, limit marked;
- ``figures/exceedance.png``: ``P(measure > x)`` against ``x`` per design, the estimate at the limit with its interval;
- ``figures/surface.png``: a response surface, the mean of one measure binned over two inputs, per design.

matplotlib is imported inside the functions.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from activegear.config.paths import field_info
from activegear.files import atomic_write_text, json_safe, prepare_output_dir
from activegear.signals.objective import measure
from activegear.study.chunk import INVALID
from activegear.study.stats import exceedance, summary

SCHEMA_VERSION = 1


def measure_label(key: str) -> str:
    """What the measure is, with its unit, for axes: "Largest stroke, left [m]"."""
    return measure(key).label


def input_label(path: str) -> str:
    """``path [unit]`` for axes (no unit for a pure number)."""
    try:
        unit = field_info(path)[0]
    except Exception:
        unit = ""
    return f"{path} [{unit}]" if unit not in ("", "1") else path


def study_summary(study, frame) -> dict:
    """The JSON document of ``summary.json``."""
    doc = {
        "schema_version": SCHEMA_VERSION,
        "study": study.name,
        "description": study.description,
        "aircraft": study.base.aircraft.name,
        "scenario": study.base.scenarios[0].name,
        "model": study.base.scenarios[0].model,
        "designs": study.design_names,
        "samples": study.samples,
        "grid_points": study.n_grid,
        "landings": study.n_landings,
        "seed": study.seed,
        "sampling": study.sampling,
        "inputs": {f.path: f.describe() for f in study.factors},
        "limits": dict(study.exceed),
        "failed": int(((frame["status"] != 0) & (frame["status"] != INVALID)).sum()),
        "invalid": int((frame["status"] == INVALID).sum()),
        "summary": summary(frame, study),
        "exceedance": exceedance(frame, study),
    }
    if study.grid_factors and study.exceed:
        doc["exceedance_by_grid_point"] = exceedance(frame, study, by_grid=True)
    return doc


def write_sweep_report(study, frame, out_dir, *, figures: bool = True) -> list[Path]:
    """Write the summary files and figures of a finished study into ``out_dir``; returns their paths."""
    import pandas as pd

    out_dir = Path(out_dir)
    doc = study_summary(study, frame)
    files = []

    def text(name, content):
        atomic_write_text(out_dir / name, content)
        files.append(out_dir / name)

    text("summary.json", json.dumps(json_safe(doc), indent=2, allow_nan=False) + "\n")
    text("summary.csv", pd.DataFrame(doc["summary"]).to_csv(index=False))
    rows = doc.get("exceedance_by_grid_point", doc["exceedance"])
    if rows:
        text("exceedance.csv", pd.DataFrame(rows).to_csv(index=False))
    text("report.md", markdown(doc))
    drawn = []
    if figures:
        prepare_output_dir(out_dir / "figures")  # also clears temporary files of a killed run
        drawn = write_figures(study, frame, out_dir / "figures")
        files += drawn
    from activegear.report.html import render_html

    text("report.html", render_html(report_blocks(doc, drawn), title=f"activegear sweep: {doc['study']}"))
    return files


def _fmt(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.4g}"


def _unit(key: str) -> str:
    try:
        unit = measure(key).axis_unit
    except Exception:  # "any": every limit at once
        return ""
    return "" if unit == "1" else unit


#: what each figure of :func:`write_figures` shows
FIGURE_CAPTIONS = {
    "histograms": "Distribution of each limited measure per design, the limit marked.",
    "exceedance": "Probability of exceeding x against x per design; at the limit, the estimate with its 95 % "
                  "Wilson interval.",
    "surface": "Response surface: the mean of one measure binned over two inputs, per design.",
}


def report_blocks(doc: dict, figures) -> list:
    """The sweep report as blocks of :mod:`activegear.report.html`: its text, tables with units, and figures.

    Parameters
    ----------
    doc : dict
        The document of ``summary.json`` (:func:`study_summary`).
    figures : list of pathlib.Path
        The PNG figures written (``figures/<name>.png``, an SVG beside each).

    Returns
    -------
    list
        Blocks for :func:`~activegear.report.html.render_html`.
    """
    from activegear.render.figures import FigureFile
    from activegear.render.tables import ReportTable

    intro = (f"{doc['landings']:,} landings: {doc['samples']:,} samples × {doc['grid_points']} grid points × "
             f"{len(doc['designs'])} designs ({', '.join(doc['designs'])}); aircraft {doc['aircraft']}, scenario "
             f"{doc['scenario']}, {doc['model']} model; {doc['sampling']} sampling, seed {doc['seed']}. Failed "
             f"landings: {doc['failed']}; not flown (inputs breaking a rule): {doc['invalid']}.")
    blocks = [("h", 1, f"Study: {doc['study']}"), ("p", intro),
              ("list", [f"`{p}` {d}" for p, d in doc["inputs"].items()])]
    if doc["exceedance"]:
        t = ReportTable("exceedance", "Exceedance probabilities (95 % Wilson interval)",
                        ["Design", "Measure", "Unit", "Limit", "Exceeded / landings", "Probability", "95 % interval"],
                        ["text", "text", "text", "value", "text", "value", "text"])
        for r in doc["exceedance"]:
            limit = r["limit"] if isinstance(r["limit"], (int, float)) and math.isfinite(r["limit"]) else None
            t.add(r["design"], r["measure"], _unit(r["measure"]), limit, f"{r['exceeded']} / {r['landings']}",
                  r["probability"], f"[{_fmt(r['ci_low'])}, {_fmt(r['ci_high'])}]")
        t.notes.append("A landing that failed (diverged) counts as exceeding every limit.")
        blocks += [("h", 2, "Exceedance probabilities"), ("table", t, False)]
    s = ReportTable("statistics", "Statistics of the measures (landings that succeeded), in each measure's unit",
                    ["Design", "Measure", "Unit", "Mean", "Std", "p05", "p50", "p95", "p99", "Max"],
                    ["text", "text", "text"] + ["value"] * 7)
    for r in doc["summary"]:
        s.add(r["design"], r["measure"], _unit(r["measure"]),
              *(r.get(k) for k in ("mean", "std", "p05", "p50", "p95", "p99", "max")))
    blocks += [("h", 2, "Statistics of the measures"), ("table", s, False)]
    if figures:
        blocks.append(("h", 2, "Figures"))
        for png in figures:
            blocks.append(("figure", FigureFile(png.stem, None, FIGURE_CAPTIONS.get(png.stem, png.stem), png,
                                                png.with_suffix(".svg"))))
    return blocks


def markdown(doc: dict) -> str:
    """``report.md``: the exceedance probabilities and the per-design statistics."""
    lines = [f"# Study: {doc['study']}", "",
             f"{doc['landings']:,} landings: {doc['samples']:,} samples × {doc['grid_points']} grid points × "
             f"{len(doc['designs'])} designs ({', '.join(doc['designs'])}); aircraft {doc['aircraft']}, "
             f"scenario {doc['scenario']}, {doc['model']} model; {doc['sampling']} sampling, seed {doc['seed']}. "
             f"Failed landings: {doc['failed']}; not flown (inputs breaking a rule): {doc['invalid']}.", "",
             "Inputs: " + "; ".join(f"`{p}` {d}" for p, d in doc["inputs"].items()), ""]
    if doc["exceedance"]:
        lines += ["## Exceedance probabilities (95 % Wilson interval)", "",
                  "| design | measure | limit | exceeded / landings | probability | 95 % interval |",
                  "|---|---|---:|---:|---:|---:|"]
        for r in doc["exceedance"]:
            lines.append(f"| {r['design']} | {r['measure']} | {_fmt(r['limit'])} | {r['exceeded']} / "
                         f"{r['landings']} | {_fmt(r['probability'])} | [{_fmt(r['ci_low'])}, {_fmt(r['ci_high'])}] |")
        lines.append("")
        lines.append("A landing that failed (diverged) counts as exceeding every limit.")
        lines.append("")
    lines += ["## Statistics of the measures (landings that succeeded)", "",
              "| design | measure | unit | mean | std | p05 | p50 | p95 | p99 | max |",
              "|---|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in doc["summary"]:
        lines.append(f"| {r['design']} | {r['measure']} | {_unit(r['measure'])} | " + " | ".join(
            _fmt(r.get(k)) for k in ("mean", "std", "p05", "p50", "p95", "p99", "max")) + " |")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------- figures
def _ok(part, key):
    x = part.loc[part["status"] == 0, key].to_numpy(dtype=float)
    return x[np.isfinite(x)]


def _plotted_measures(study) -> list[str]:
    return list(study.exceed) or list(study.measures[:4])


def write_figures(study, frame, folder: Path) -> list[Path]:
    from activegear.render.figures import save_png_svg

    files = []
    for name, fig in (("histograms.png", histogram_figure(study, frame)),
                      ("exceedance.png", exceedance_figure(study, frame)),
                      ("surface.png", surface_figure(study, frame))):
        if fig is not None:  # PNG for the HTML report, SVG beside it like the other reports
            png, _ = save_png_svg(fig, folder / name.removesuffix(".png"), 120)
            files.append(png)
    return files


def _grid(n: int):
    cols = min(n, 2)
    return math.ceil(n / cols), cols


def histogram_figure(study, frame):
    """The distribution of each limited measure (or of the first measures), one panel each, designs overlaid."""
    from activegear.render.figures import pyplot

    plt = pyplot()
    keys = _plotted_measures(study)
    rows, cols = _grid(len(keys))
    fig, axes = plt.subplots(rows, cols, figsize=(6.0 * cols, 3.6 * rows), squeeze=False)
    designs = list(dict.fromkeys(frame["design"]))
    for ax, key in zip(axes.flat, keys):
        values = [_ok(frame[frame["design"] == d], key) for d in designs]
        finite = np.concatenate(values) if values else np.zeros(0)
        if finite.size == 0:
            ax.text(0.5, 0.5, "no successful landing", ha="center", transform=ax.transAxes)
            continue
        lo, hi = float(finite.min()), float(finite.max())
        if key in study.exceed:
            lo, hi = min(lo, study.exceed[key]), max(hi, study.exceed[key])
        bins = np.linspace(lo, hi if hi > lo else lo + 1.0, 41)
        for d, x in zip(designs, values):
            ax.hist(x, bins=bins, histtype="step", lw=1.5, label=f"{d} ({x.size:,})")
        if key in study.exceed:
            ax.axvline(study.exceed[key], color="crimson", ls="--", lw=1.2, label=f"limit {study.exceed[key]:g}")
        ax.set_xlabel(measure_label(key))
        ax.set_ylabel("landings")
        ax.set_title(key, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    for ax in list(axes.flat)[len(keys):]:
        ax.set_visible(False)
    fig.suptitle(f"{study.name}: distribution of the measures ({study.n_landings:,} landings)")
    fig.tight_layout()
    return fig


def exceedance_figure(study, frame):
    """``P(measure > x)`` against ``x``, designs overlaid; the estimate at each limit with its 95 % interval."""
    from activegear.render.figures import log_axis, pyplot

    plt = pyplot()
    keys = _plotted_measures(study)
    rows, cols = _grid(len(keys))
    fig, axes = plt.subplots(rows, cols, figsize=(6.0 * cols, 4.6 * rows), squeeze=False)
    table = {(r["design"], r["measure"]): r for r in exceedance(frame, study)}
    designs = list(dict.fromkeys(frame["design"]))
    for ax, key in zip(axes.flat, keys):
        floor, zero = 1.0, False
        for d in designs:
            part = frame[(frame["design"] == d) & (frame["status"] != INVALID)]
            n = len(part)
            if n == 0:
                continue
            x = np.sort(_ok(part, key))
            # P(X > x_j): the landings above x_j, failed ones (unknown, counted above every x) included
            p = (n - np.arange(1, x.size + 1)) / n
            floor = min(floor, 0.5 / n)
            line, = ax.step(x, np.maximum(p, 0.5 / n), where="post", lw=1.5, label=d)
            r = table.get((d, key))
            if r is None:
                continue
            if r["exceeded"]:
                est = r["probability"]
                ax.errorbar([r["limit"]], [est], yerr=[[est - max(r["ci_low"], 0.5 / n)], [r["ci_high"] - est]],
                            fmt="o", color=line.get_color(), capsize=3, ms=4)
            else:  # none exceeded: the estimate 0 has no place on a log axis, its upper bound has
                ax.plot([r["limit"]], [r["ci_high"]], "v", color=line.get_color(), ms=6)
                zero = True
        if key in study.exceed:
            ax.axvline(study.exceed[key], color="crimson", ls="--", lw=1.2, label=f"limit {study.exceed[key]:g}")
            ax.plot([], [], "o", color="0.3", ms=4, label="at the limit: estimate and 95 % interval")
            if zero:
                ax.plot([], [], "v", color="0.3", ms=6, label="none exceeded: 95 % upper bound")
        ax.set_yscale("log")
        log_axis(ax.yaxis)
        ax.set_ylim(floor * 0.8, 1.2)
        ax.set_xlabel(measure_label(key))
        ax.set_ylabel("P(measure > x)")
        ax.set_title(key, fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)  # below: the curves fill the axes
    for ax in list(axes.flat)[len(keys):]:
        ax.set_visible(False)
    fig.suptitle(f"{study.name}: probability of exceeding x (failed landings count as exceeding"
                 + ("; 95 % Wilson intervals at the limits)" if study.exceed else ")"))
    fig.tight_layout()
    return fig


def _edges(study, path: str, values: np.ndarray, bins: int = 16) -> np.ndarray:
    grid = next((f.grid for f in study.grid_factors if f.path == path), None)
    if grid is not None:
        g = np.unique(np.asarray(grid, dtype=float))
        if g.size == 1:
            return np.array([g[0] - 0.5, g[0] + 0.5])
        mid = 0.5 * (g[1:] + g[:-1])
        return np.concatenate([[g[0] - (mid[0] - g[0])], mid, [g[-1] + (g[-1] - mid[-1])]])
    lo, hi = float(np.min(values)), float(np.max(values))
    return np.linspace(lo, hi if hi > lo else lo + 1.0, bins + 1)


def surface_figure(study, frame):
    """The mean of the surface measure binned over two inputs, one panel per design (None without a surface)."""
    if study.surface is None:
        return None
    from scipy.stats import binned_statistic_2d

    from activegear.render.figures import pyplot

    plt = pyplot()
    key, xp, yp = study.surface
    ok = frame[frame["status"] == 0]
    ok = ok[np.isfinite(ok[key].to_numpy(dtype=float))]
    if ok.empty:
        return None
    designs = list(dict.fromkeys(frame["design"]))
    xe = _edges(study, xp, ok[xp].to_numpy(dtype=float))
    ye = _edges(study, yp, ok[yp].to_numpy(dtype=float))
    means = []
    for d in designs:
        part = ok[ok["design"] == d]
        if part.empty:
            means.append(np.full((xe.size - 1, ye.size - 1), np.nan))
            continue
        stat = binned_statistic_2d(part[xp].to_numpy(dtype=float), part[yp].to_numpy(dtype=float),
                                   part[key].to_numpy(dtype=float), statistic="mean", bins=[xe, ye])
        means.append(stat.statistic)
    finite = np.concatenate([m[np.isfinite(m)] for m in means])
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    fig, axes = plt.subplots(1, len(designs), figsize=(4.8 * len(designs) + 1.2, 4.2), squeeze=False,
                             layout="constrained")
    mesh = None
    for ax, d, m in zip(axes[0], designs, means):
        mesh = ax.pcolormesh(xe, ye, m.T, vmin=vmin, vmax=vmax, cmap="viridis", shading="flat")
        ax.set_title(d)
        ax.set_xlabel(input_label(xp))
        ax.set_ylabel(input_label(yp))
        for f in study.grid_factors:  # a grid's axis: ticks at its values
            if f.path == xp:
                ax.set_xticks(sorted(set(f.grid)))
            if f.path == yp:
                ax.set_yticks(sorted(set(f.grid)))
    cbar = fig.colorbar(mesh, ax=list(axes[0]), shrink=0.9)
    cbar.set_label(measure_label(key))
    if key in study.exceed:
        cbar.ax.axhline(study.exceed[key], color="crimson", lw=2)
    note = f"; limit {study.exceed[key]:g}: red line on the colour bar" if key in study.exceed else ""
    fig.suptitle(f"{study.name}: mean of {key} per bin\n(over the other inputs; blank: no landing{note})",
                 fontsize=10)
    return fig
