"""Load combinations of a rolling landing (SPEC §8): each gear's ground loads at its three extremes.

For each gear, the (vertical, drag, side) triple at the recorded sample where

- ``max vertical``: the vertical load ``vertical_force_{gear}`` is largest;
- ``spin-up``: the drag ``drag_force_{gear}`` (positive aft) is largest;
- ``spring-back``: the drag is smallest, the most forward load (0 at the first
  sample, before touchdown, if the gear never springs forward).

Axes and signs are SPEC §8's: vertical up on the aircraft (≥ 0), drag positive aft,
side positive outboard; all in N, times in s. The first sample wins a tie.
"""

from __future__ import annotations

import numpy as np

from activegear.signals.engineering import GEAR_NAMES

#: the three conditions, each with the channel and the extreme that selects its sample
CONDITIONS = (("max vertical", "vertical_force", np.argmax), ("spin-up", "drag_force", np.argmax),
              ("spring-back", "drag_force", np.argmin))
COLUMNS = ("gear", "condition", "time [s]", "vertical [N]", "drag [N]", "side [N]")


def load_combinations(resp, index: int = 0):
    """Each gear's (vertical, drag, side) ground loads at its max vertical, spin-up and spring-back.

    Parameters
    ----------
    resp : TouchdownResponse
        A response simulated with ``record=True`` and engineering channels (the default).
        The extremes are those of the recorded samples: record at ``output_rate =
        sample_rate`` for them to be the engineering measures' (``drag_force_peak``).
    index : int, optional
        The design's row.

    Returns
    -------
    pandas.DataFrame
        Columns ``gear``, ``condition`` (``"max vertical"``, ``"spin-up"``, ``"spring-back"``),
        ``time [s]``, ``vertical [N]``, ``drag [N]`` (positive aft), ``side [N]`` (positive
        outboard); 9 rows (nose, left, right, each in that order of conditions). Empty (no
        rows, the same columns) for a landing without forward speed: it has no drag. NaN
        values for a design that failed.

    Raises
    ------
    ValueError
        If nothing was recorded.
    """
    import pandas as pd

    if not resp.model.rolling:
        return pd.DataFrame({c: pd.Series(dtype=object if c in COLUMNS[:2] else float) for c in COLUMNS})
    ok = bool(resp.success[index])
    rows = []
    for gear in GEAR_NAMES:
        loads = {name: resp.channel(f"{name}_{gear}")[index] for name in ("vertical_force", "drag_force", "side_force")}
        for condition, name, pick in CONDITIONS:
            k = int(pick(loads[name]))
            values = (resp.t[k], loads["vertical_force"][k], loads["drag_force"][k], loads["side_force"][k])
            rows.append((gear, condition, *(float(v) if ok else np.nan for v in values)))
    return pd.DataFrame(rows, columns=list(COLUMNS))


def load_combinations_to_dict(table) -> dict:
    """JSON-safe form of a :func:`load_combinations` table (the ``load_combinations`` key of ``simulate --json``).

    Parameters
    ----------
    table : pandas.DataFrame
        As :func:`load_combinations` returns it.

    Returns
    -------
    dict
        ``{gear: {condition: {"time_s", "vertical_N", "drag_N", "side_N"}}}`` in s and N,
        None for NaN; empty for an empty table (a landing without forward speed).
    """
    doc: dict = {}
    for row in table.itertuples(index=False):
        cell = dict(zip(("time_s", "vertical_N", "drag_N", "side_N"),
                        (float(v) if np.isfinite(v) else None for v in row[2:])))
        doc.setdefault(row[0], {})[row[1]] = cell
    return doc
