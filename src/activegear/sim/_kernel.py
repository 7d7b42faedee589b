"""Compiled core: fixed-step RK4 over a batch of touchdowns (numba only).

Each thread integrates its designs in lockstep groups of up to ``LANES`` lanes.
Every per-design quantity is a row of a flat array (lane ``j`` of row ``r`` at
``r * LANES + j``) and every step is a loop over the lanes without calls or
branches, which the compiler turns into SIMD instructions. A lane's arithmetic
depends on its own data only, so a design's result does not depend on the
designs that share its group.

A passive design of the paper's model in a landing without sequential contact is
linear, ``ẏ = A y``: it is stepped exactly, ``y(t + Δt) = exp(A Δt) y(t)``, with
the transition matrix that ``_pack`` puts in its parameter row (``P_EXACT``,
``P_PHI``). The right-hand side is in ``_rhs``, the engineering channels and
events in ``_engineering``, the array layout in ``_columns``.

Everything here works on float64 arrays laid out by ``_pack``; no config objects,
no I/O, no raising. Failures are written as status codes (:class:`activegear.errors.Status`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from activegear.constants import GRAVITY
from activegear.errors import Status
from activegear.signals.layout import C_ENGINEERING, C_N, N_CH, N_CH_ACTIVE, N_CH_PASSIVE
from activegear.sim._cost import partial_cost as _partial_cost
from activegear.sim._columns import (
    LANES, N_EXTRA, N_PARAM, N_PHI, N_Q, N_WK, N_Y, N_Y_ROLLING, P_ACTIVE, P_BOUND, P_EXACT, P_OLEO_ANY, P_PHI,
    P_PHYSICAL, P_ROLLING, P_RUNWAY, P_UNILATERAL, Q_DISS, X_BOTTOM, X_PREV_PD, X_TOUCHDOWN, P_FORWARD, Q_SURGE,
    P_DRIFT, P_CRAB, Q_SWAY, Q_YAW,
)
from activegear.sim._engineering import engineering_channels, events, rolling_energy, rolling_events
from activegear.sim._rhs import WORK_FAIL, WORK_FILTER, rhs, workspace

__all__ = ["LANES", "N_EXTRA", "N_PARAM", "N_PHI", "simulate_batch"]

#: A hash of the sources this module's compiled code depends on (see ``_stamp``): numba's cache of
#: this file is renewed only when this file changes. ``python -m activegear.sim._stamp --write``.
SOURCES_STAMP = "445d72b0578e3922"

BOUND_ANGLE = 1.0   # rad
#: Samples between two checks of the partial cost against a row's bound.
CHECK_EVERY = 50

#: Lane status while a design is still being integrated.
ALIVE = -1
# plain ints for a conditional that mixes them with ALIVE (numba 0.60 cannot unify IntEnum and int)
_NONFINITE, _BOUND = int(Status.NONFINITE), int(Status.BOUND)

#: Levels of the engineering measures (see simulate_batch).
ENGINEERING_NONE, ENGINEERING_PEAKS, ENGINEERING_ALL = 0, 1, 2


@njit(cache=True, error_model="numpy")
def _load_factor(DY, AUX, m):
    """The load factor channel ``1 − z̈/g`` alone (the other engineering channels are not asked for)."""
    for j in range(m):
        AUX[C_N * LANES + j] = 1.0 - DY[6 * LANES + j] / GRAVITY


@njit(cache=True, error_model="numpy")
def _accumulate(AUX, lo, hi, t, w, SUMSQ, PEAK, ITAE, TOTAL, FLAG, m):
    """Add one sample of channels ``lo..hi``; returns how many lanes are not finite (marked 1 in ``FLAG``)."""
    wt = w * t
    for j in range(m):
        TOTAL[j] = 0.0
    for c in range(lo, hi):
        for j in range(m):
            x = AUX[c * LANES + j]
            ax = abs(x)
            sq = x * x
            TOTAL[j] += sq
            SUMSQ[c * LANES + j] += sq
            PEAK[c * LANES + j] = max(PEAK[c * LANES + j], ax)
            ITAE[c * LANES + j] += wt * ax
    bad = 0
    for j in range(m):
        if not math.isfinite(TOTAL[j]):
            FLAG[j] = 1.0
            bad += 1
    return bad


@njit(cache=True, error_model="numpy")
def _extremes(AUX, lo, hi, VMAX, VMIN, m):
    """Largest and smallest value of channels ``lo..hi`` so far."""
    for c in range(lo, hi):
        for j in range(m):
            x = AUX[c * LANES + j]
            VMAX[c * LANES + j] = max(VMAX[c * LANES + j], x)
            VMIN[c * LANES + j] = min(VMIN[c * LANES + j], x)


@njit(cache=True, error_model="numpy")
def _linear_step(P, Y, YT, m):
    """``y <- Φ y`` with ``Φ`` at ``P[P_PHI:]`` (row-major); sums in pairs for a shorter dependency chain."""
    for r in range(12):
        b = P_PHI + 12 * r
        for j in range(m):
            YT[r * LANES + j] = (
                ((P[b * LANES + j] * Y[j] + P[(b + 1) * LANES + j] * Y[LANES + j]
                  + P[(b + 2) * LANES + j] * Y[2 * LANES + j])
                 + (P[(b + 3) * LANES + j] * Y[3 * LANES + j] + P[(b + 4) * LANES + j] * Y[4 * LANES + j]
                    + P[(b + 5) * LANES + j] * Y[5 * LANES + j]))
                + ((P[(b + 6) * LANES + j] * Y[6 * LANES + j] + P[(b + 7) * LANES + j] * Y[7 * LANES + j]
                    + P[(b + 8) * LANES + j] * Y[8 * LANES + j])
                   + (P[(b + 9) * LANES + j] * Y[9 * LANES + j] + P[(b + 10) * LANES + j] * Y[10 * LANES + j]
                      + P[(b + 11) * LANES + j] * Y[11 * LANES + j])))
    for r in range(12):
        for j in range(m):
            Y[r * LANES + j] = YT[r * LANES + j]


@njit(cache=True, error_model="numpy")
def _stage(Y, DYS, STEP, c, YT, ny, m):
    """``YT = Y + (c h) DYS`` per lane, over the first ``ny`` state rows."""
    for k in range(ny):
        for j in range(m):
            YT[k * LANES + j] = Y[k * LANES + j] + c * STEP[j] * DYS[k * LANES + j]


@njit(cache=True, error_model="numpy")
def _rk4_update(Y, DY1, DY2, DY3, DY4, STEP, ny, m):
    for k in range(ny):
        for j in range(m):
            Y[k * LANES + j] += STEP[j] / 6.0 * (DY1[k * LANES + j] + 2.0 * (DY2[k * LANES + j] + DY3[k * LANES + j])
                                                 + DY4[k * LANES + j])


@njit(cache=True, error_model="numpy")
def _check(P, Y, LSTATUS, LEND, s, m):
    """Mark lanes whose state is not finite or beyond a physical bound; returns how many lanes ended."""
    ended = 0
    for j in range(m):
        finite = True
        for k in range(12):
            finite = finite & math.isfinite(Y[k * LANES + j])
        bound = P[P_BOUND * LANES + j]
        far = ((abs(Y[j]) > bound) | (abs(Y[3 * LANES + j]) > bound) | (abs(Y[4 * LANES + j]) > bound)
               | (abs(Y[5 * LANES + j]) > bound) | (abs(Y[LANES + j]) > BOUND_ANGLE)
               | (abs(Y[2 * LANES + j]) > BOUND_ANGLE))
        st = _NONFINITE if not finite else (_BOUND if far else ALIVE)
        if LSTATUS[j] == ALIVE and st != ALIVE:
            LSTATUS[j] = st
            LEND[j] = s
        ended += 0 if LSTATUS[j] == ALIVE else 1
    return ended


@njit(cache=True, error_model="numpy")
def _mark(FLAG, LSTATUS, LEND, status, s, m):
    """Give ``status`` at sample ``s`` to the live lanes flagged in ``FLAG``."""
    for j in range(m):
        if FLAG[j] != 0.0 and LSTATUS[j] == ALIVE:
            LSTATUS[j] = status
            LEND[j] = s


@njit(cache=True, error_model="numpy")
def _retire(lanes, ROW, LSTATUS, LEND, m, out):
    """Write out the lanes that ended and close the gaps (order kept); returns the number of live lanes."""
    P, Y, LW, LATCH, DY1, AUX, SUMSQ, PEAK, ITAE, VMAX, VMIN, XF, EXTRA, STEP, NSUB = lanes
    sumsq, peak, itae, vmax, vmin, extra, status, last = out
    k = 0
    for j in range(m):
        i = ROW[j]
        if LSTATUS[j] != ALIVE:
            status[i] = LSTATUS[j]
            last[i] = LEND[j]
            for c in range(N_CH):
                sumsq[i, c] = SUMSQ[c * LANES + j]
                peak[i, c] = PEAK[c * LANES + j]
                itae[i, c] = ITAE[c * LANES + j]
                vmax[i, c] = VMAX[c * LANES + j]
                vmin[i, c] = VMIN[c * LANES + j]
            for r in range(N_EXTRA):
                extra[i, r] = EXTRA[r * LANES + j]
            continue
        if k != j:
            for arr in lanes:
                for r in range(arr.shape[0] // LANES):
                    arr[r * LANES + k] = arr[r * LANES + j]
            ROW[k] = i
            LSTATUS[k] = ALIVE
            LEND[k] = LEND[j]
        k += 1
    return k


@njit(cache=True, error_model="numpy")
def _start(rows, params, y0, nsub, dt_sample, lanes, ROW, LSTATUS, LEND):
    """Load the designs ``rows`` into the lanes, every accumulator and event at its start."""
    P, Y, LW, LATCH, DY1, AUX, SUMSQ, PEAK, ITAE, VMAX, VMIN, XF, EXTRA, STEP, NSUB = lanes
    for j in range(rows.shape[0]):
        i = rows[j]
        for r in range(N_PARAM):
            P[r * LANES + j] = params[i, r]
        for k in range(N_Y_ROLLING):  # the wheels start at rest, the axles undeflected
            Y[k * LANES + j] = y0[i, k] if k < N_Q else 0.0
        Y[Q_SURGE * LANES + j] = P[P_FORWARD * LANES + j]  # at the touchdown's forward speed, drift and crab
        Y[Q_SWAY * LANES + j] = P[P_DRIFT * LANES + j]
        Y[Q_YAW * LANES + j] = math.radians(P[P_CRAB * LANES + j])
        for k in range(3):
            LW[k * LANES + j] = 0.0
            LATCH[k * LANES + j] = 0.0
        for c in range(N_CH):
            SUMSQ[c * LANES + j] = 0.0
            PEAK[c * LANES + j] = 0.0
            ITAE[c * LANES + j] = 0.0
            VMAX[c * LANES + j] = -math.inf
            VMIN[c * LANES + j] = math.inf
        for k in range(N_WK):
            XF[k * LANES + j] = 0.0
        for r in range(N_EXTRA):
            EXTRA[r * LANES + j] = 0.0
        for k in range(3):
            EXTRA[(X_TOUCHDOWN + k) * LANES + j] = math.inf
            EXTRA[(X_BOTTOM + k) * LANES + j] = math.inf
        NSUB[j] = nsub[i]
        STEP[j] = dt_sample / nsub[i]
        ROW[j] = i
        LSTATUS[j] = ALIVE
        LEND[j] = 0


@njit(cache=True, error_model="numpy")
def _run_group(rows, params, y0, nsub, n_samples, dt_sample, record_every, level, cost_w, bound,
               out, rec, buffers):
    """Integrate the designs ``rows`` (at most LANES, all of one kind, sorted by ``nsub`` largest first) in lockstep.

    In substep ``k`` of a sample only the lanes with more than ``k`` substeps
    move: a prefix of the lanes, since they are sorted. A design that ends
    (diverged, or stopped by its bound) is written out and its lane closed, so
    the others carry on undisturbed.
    """
    lanes, YT, DY2, DY3, DY4, TOTAL, ROW, LSTATUS, LEND, work = buffers
    P, Y, LW, LATCH, DY1, AUX, SUMSQ, PEAK, ITAE, VMAX, VMIN, XF, EXTRA, STEP, NSUB = lanes
    _start(rows, params, y0, nsub, dt_sample, lanes, ROW, LSTATUS, LEND)
    m = rows.shape[0]
    first = rows[0]
    exact = params[first, P_EXACT] > 0.0
    active = params[first, P_ACTIVE] > 0.0
    unilateral = params[first, P_UNILATERAL] > 0.0
    physical = params[first, P_PHYSICAL] > 0.0
    oleo = params[first, P_OLEO_ANY] > 0.0
    rolling = params[first, P_ROLLING] > 0.0
    n_std = N_CH_ACTIVE if active else N_CH_PASSIVE
    full = level >= ENGINEERING_ALL
    # the wheels' rows lie past the energy integrals: a rolling landing integrates them all
    ny = N_Y_ROLLING if rolling else (N_Y if full else N_Q)
    stoppable = False
    for j in range(m):
        stoppable = stoppable or bound[rows[j]] < math.inf
    FAIL, FILTER = work[WORK_FAIL], work[WORK_FILTER]
    kind, lane = (active, unilateral, physical, oleo, full, rolling), (LW, LATCH, STEP)
    for s in range(n_samples + 1):
        t = s * dt_sample
        FAIL[:m] = 0.0
        # first RK stage of this sample doubles as the channel evaluation
        if rhs(P, Y, DY1, AUX, lane, work, kind, m, (t, 0.0), True) > 0:
            _mark(FAIL, LSTATUS, LEND, Status.LOOP, s, m)
            m = _retire(lanes, ROW, LSTATUS, LEND, m, out)
        w = dt_sample if 0 < s < n_samples else 0.5 * dt_sample
        FAIL[:m] = 0.0
        bad = 0
        if m > 0 and level >= ENGINEERING_PEAKS:
            if not full:
                _load_factor(DY1, AUX, m)
                _extremes(AUX, 0, n_std, VMAX, VMIN, m)
                _extremes(AUX, C_N, C_N + 1, VMAX, VMIN, m)
        if m > 0 and full:
            if exact:  # exact stepping moves q and q̇ only: integrate the dissipated power on the samples
                for j in range(m):
                    pd = DY1[Q_DISS * LANES + j]
                    Y[Q_DISS * LANES + j] += 0.0 if s == 0 else 0.5 * dt_sample * (EXTRA[X_PREV_PD * LANES + j] + pd)
                    EXTRA[X_PREV_PD * LANES + j] = pd
            engineering_channels(P, Y, LATCH, DY1, AUX, XF, FILTER, t, m, unilateral, oleo)
            if rolling:
                rolling_energy(P, Y, AUX, m)
            events(P, AUX, EXTRA, t, dt_sample, s, m)
            if rolling:
                rolling_events(AUX, EXTRA, t, dt_sample, s, m)
            _extremes(AUX, 0, n_std, VMAX, VMIN, m)
            _extremes(AUX, C_ENGINEERING, N_CH, VMAX, VMIN, m)
            bad += _accumulate(AUX, C_ENGINEERING, N_CH, t, w, SUMSQ, PEAK, ITAE, TOTAL, FAIL, m)
        if m > 0:
            bad += _accumulate(AUX, 0, n_std, t, w, SUMSQ, PEAK, ITAE, TOTAL, FAIL, m)
        if bad > 0:
            _mark(FAIL, LSTATUS, LEND, Status.NONFINITE, s, m)
            m = _retire(lanes, ROW, LSTATUS, LEND, m, out)
        if m == 0:
            return
        if record_every > 0 and s % record_every == 0:
            jr = s // record_every
            for j in range(m):
                for c in range(N_CH):
                    rec[ROW[j], c, jr] = AUX[c * LANES + j]
        if s == n_samples:
            break
        if stoppable and s % CHECK_EVERY == 0 and s > 0:
            stopped = 0
            for j in range(m):
                i = ROW[j]
                if bound[i] < math.inf:
                    cost = _partial_cost(cost_w[i], 0, n_std, n_samples, SUMSQ[j::LANES], PEAK[j::LANES],
                                         ITAE[j::LANES], VMAX[j::LANES])
                    if level >= ENGINEERING_PEAKS:
                        cost += _partial_cost(cost_w[i], C_ENGINEERING, N_CH, n_samples, SUMSQ[j::LANES],
                                              PEAK[j::LANES], ITAE[j::LANES], VMAX[j::LANES])
                    if cost > bound[i]:
                        LSTATUS[j] = Status.STOPPED
                        LEND[j] = s
                        stopped += 1
            if stopped > 0:
                m = _retire(lanes, ROW, LSTATUS, LEND, m, out)
                if m == 0:
                    return
        if exact:
            _linear_step(P, Y, YT, m)
        else:
            FAIL[:m] = 0.0  # a lane whose loop fails in any stage ends at this sample
            ms = m
            for sub in range(int(NSUB[0])):
                while ms > 0 and NSUB[ms - 1] <= sub:
                    ms -= 1
                if sub > 0:
                    rhs(P, Y, DY1, AUX, lane, work, kind, ms, (t, float(sub)), False)
                for DYS, DY_next, c in ((DY1, DY2, 0.5), (DY2, DY3, 0.5), (DY3, DY4, 1.0)):
                    _stage(Y, DYS, STEP, c, YT, ny, ms)
                    rhs(P, YT, DY_next, AUX, lane, work, kind, ms, (t, sub + c), False)
                _rk4_update(Y, DY1, DY2, DY3, DY4, STEP, ny, ms)
                if unilateral:
                    for i in range(3):
                        for j in range(ms):
                            LATCH[i * LANES + j] = (1.0 if Y[(3 + i) * LANES + j] >= P[(P_RUNWAY + i) * LANES + j]
                                                    else LATCH[i * LANES + j])
            _mark(FAIL, LSTATUS, LEND, Status.LOOP, s, m)
        if _check(P, Y, LSTATUS, LEND, s, m) > 0:
            m = _retire(lanes, ROW, LSTATUS, LEND, m, out)
            if m == 0:
                return
    for j in range(m):
        LSTATUS[j] = Status.OK
        LEND[j] = n_samples
    _retire(lanes, ROW, LSTATUS, LEND, m, out)


@njit(cache=True, error_model="numpy")
def _buffers():
    """One thread's lane arrays (all flat, row stride LANES)."""
    lanes = (np.zeros(N_PARAM * LANES), np.zeros(N_Y_ROLLING * LANES), np.zeros(3 * LANES), np.zeros(3 * LANES),
             np.zeros(N_Y_ROLLING * LANES), np.zeros(N_CH * LANES), np.zeros(N_CH * LANES), np.zeros(N_CH * LANES),
             np.zeros(N_CH * LANES), np.zeros(N_CH * LANES), np.zeros(N_CH * LANES), np.zeros(N_WK * LANES),
             np.zeros(N_EXTRA * LANES), np.zeros(LANES), np.zeros(LANES))
    row = np.zeros(LANES, dtype=np.int64)
    lane_status = np.zeros(LANES, dtype=np.int64)
    lane_end = np.zeros(LANES, dtype=np.int64)
    return (lanes, np.zeros(N_Y_ROLLING * LANES), np.zeros(N_Y_ROLLING * LANES), np.zeros(N_Y_ROLLING * LANES),
            np.zeros(N_Y_ROLLING * LANES),
            np.zeros(LANES), row, lane_status, lane_end, workspace())


@njit(cache=True, parallel=True, error_model="numpy")
def simulate_batch(order, group_start, thread_start, params, y0, nsub, n_samples, dt_sample, record_every,
                   level, cost_w, bound, out, rec):
    """Integrate the rows of ``params``/``y0`` listed in ``order``, group by group.

    ``order[group_start[g]:group_start[g + 1]]`` are the rows of group ``g`` (at
    most LANES, of one kind, sorted by ``nsub`` largest first); thread ``t`` runs
    groups ``thread_start[t]`` to ``thread_start[t + 1]``.

    ``level`` of the engineering measures: ``ENGINEERING_NONE``; ``ENGINEERING_PEAKS``,
    the extremes of every accumulated channel and of the load factor; or
    ``ENGINEERING_ALL``, also the energy integrals, every engineering channel and
    the events.

    ``cost_w`` (n_batch, N_KINDS, N_CH) weighs the ITAE, peak, RMS and maximum of
    every channel and ``bound`` (n_batch,) is the cost above which a row may stop
    early (``inf``: never).

    Outputs (preallocated), ``out = (sumsq, peak, itae, vmax, vmin, extra, status,
    last)``: ``sumsq``, ``peak``, ``itae``, ``vmax``, ``vmin`` (n_batch, N_CH) over the
    sample grid ``t_s = s*dt_sample, s = 0..n_samples``; ``extra`` (n_batch, N_EXTRA)
    the events (``_columns.X_*``); ``status`` and ``last`` (n_batch,); ``rec``
    (n_batch, N_CH, n_rec) every ``record_every`` samples.
    """
    for t in prange(thread_start.shape[0] - 1):
        buffers = _buffers()
        for g in range(thread_start[t], thread_start[t + 1]):
            _run_group(order[group_start[g]:group_start[g + 1]], params, y0, nsub, n_samples, dt_sample,
                       record_every, level, cost_w, bound, out, rec, buffers)

