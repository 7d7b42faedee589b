"""Shared helpers of the tests."""

from __future__ import annotations

import numpy as np

from activegear.signals import layout

#: the xdist group (``--dist loadgroup``) of the tests that read the ``smoke_study`` fixture: one worker runs it once
SMOKE_STUDY = "smoke-study"

#: reference channel key -> first kernel row
REFERENCE_ROWS = {
    "q": layout.C_Q, "qd": layout.C_QD, "qdd": layout.C_QDD, "rd": layout.C_RD, "rv": layout.C_RV, "ra": layout.C_RA,
    "fs": layout.C_FS, "ft": layout.C_FT, "f": layout.C_F, "l": layout.C_L, "flow": layout.C_FLOW,
}
#: and those of the engineering channels (the energy balance's residual is rounding: compared apart)
ENGINEERING_ROWS = {
    "n": layout.C_N, "aw": layout.C_AW, "power": layout.C_POWER, "hydraulic": layout.C_EHYD, "delta": layout.C_DELTA,
    "kinetic": layout.C_EKIN, "potential": layout.C_EPOT, "spring": layout.C_ESPRING, "dissipated": layout.C_EDISS,
    "lift_work": layout.C_WLIFT, "actuator_work": layout.C_WACT, "lift": layout.C_LIFT,
}


def compare_to_reference(resp, index, ref, *, floor, rows=None):
    """Largest relative difference of every RMS and ITAE measure between a kernel row and the reference.

    Channels whose reference value is below ``floor`` times the largest value of their
    group (e.g. the roll of a symmetric landing, an inactive actuator) are compared
    absolutely against that floor instead.
    """
    worst, where = 0.0, None
    rows = REFERENCE_ROWS if rows is None else rows
    for kind, raw in (("rms", resp.raw_rms), ("itae", resp.raw_itae)):
        for key, row in rows.items():
            expected = np.atleast_1d(ref[f"{kind}.{key}"])
            got = raw[index, row:row + expected.size]
            scale = max(np.max(np.abs(expected)), 1e-300)
            for j, (g, e) in enumerate(zip(got, expected)):
                if abs(e) < floor * scale:
                    err = abs(g - e) / scale
                else:
                    err = abs(g - e) / abs(e)
                if err > worst:
                    worst, where = err, (kind, key, j, g, e)
    return worst, where


#: the gears in the order of the channels' ``_{gear}`` suffixes
GEARS = ("nose", "left", "right")
#: a side load's sign: outboard is to the left for the left gear
OUTBOARD = np.array([1.0, -1.0, 1.0])


def gear_channels(resp, name, index=0):
    """Channel ``name_{gear}`` of design ``index`` for each gear, shape (3, n_samples)."""
    return np.array([resp.channel(f"{name}_{g}")[index] for g in GEARS])
