"""Tables of measures for the terminal (rich); a report's tables are :mod:`activegear.render.tables`."""

from __future__ import annotations

import numpy as np

from activegear.signals.channels import CHANNELS, MEASURES


def _design_table(title: str, names):
    """An empty rich Table with a measure and a unit column, then one column per design."""
    from rich.table import Table

    table = Table(title=title, title_justify="left")
    table.add_column("measure")
    table.add_column("unit")
    for name in names:
        table.add_column(name, justify="right")
    return table


def measures_rich_table(resp):
    """rich Table of RMS and peak of the paper's measures and the two objectives, one column per design."""
    from rich.text import Text

    table = _design_table(f"{resp.aircraft.name} — {resp.scenario.name} landing", resp.names)
    for kind in ("rms", "peak"):
        for m in MEASURES:
            values = getattr(resp, kind)(m)
            table.add_row(f"{kind} {m.replace('_', ' ')}", CHANNELS[m].unit,
                          *[_fmt(v, ok) for v, ok in zip(values, resp.success)])
    for obj in ("type1", "type2"):
        table.add_row(f"ITAE {obj}", "", *[_fmt(v, ok) for v, ok in zip(getattr(resp, obj), resp.success)])
    table.add_row("status", "", *["ok" if ok else Text("diverged", style="red") for ok in resp.success])
    return table


def engineering_rich_table(resp):
    """rich Table of the engineering measures (:mod:`activegear.signals.engineering`), one column per design."""
    from activegear.signals.engineering import GEAR_NAMES
    from activegear.signals.engineering import MEASURES, ROLLING_MEASURES

    table = _design_table(f"Engineering measures ({resp.scenario.model} model)", resp.names)
    if resp.raw_max is None:
        return table
    values = resp.engineering()
    for key, m in {**MEASURES, **ROLLING_MEASURES}.items():
        if key not in values:  # the rolling wheels' (a forward speed)
            continue
        rows = [(key, values[key])] if not m.per_gear else [
            (f"{key} {g}", values[key][:, i]) for i, g in enumerate(GEAR_NAMES)]
        for label, column in rows:
            cells = [("yes" if v else "no") if column.dtype == bool else _fmt(v, ok)
                     for v, ok in zip(column, resp.success & np.isfinite(column.astype(float)))]
            table.add_row(label.replace("_", " ") + (f" ({m.note})" if m.note else ""), m.unit, *cells)
    return table


def load_combinations_rich_table(table, design: str):
    """rich Table of one design's load combinations (:func:`activegear.signals.load_combinations`), in ms and kN."""
    from rich.table import Table

    out = Table(title=f"Load combinations, {design} (drag aft, side outboard)", title_justify="left")
    for name in ("gear", "condition", "time [ms]", "vertical [kN]", "drag [kN]", "side [kN]"):
        out.add_column(name, justify="left" if name in ("gear", "condition") else "right")
    for row in table.itertuples(index=False):
        t, v, d, s = row[2:]
        ok = bool(np.isfinite([t, v, d, s]).all())
        out.add_row(row[0], row[1], _fmt(1e3 * t, ok), *[_fmt(1e-3 * x, ok) for x in (v, d, s)])
    return out


#: magnitudes below this (SI units) are rounding, e.g. the roll of a symmetric landing, and print as 0
ROUNDING = 1e-12


def _fmt(value: float, ok: bool) -> str:
    if not ok:
        return "—"
    return "0" if abs(value) < ROUNDING else f"{value:.4g}"
