"""Compiled engineering channels and per-landing events, once per sample (numba only).

From the state and its rates at a sample: the load factor ``1 − z̈/g``, the
ISO 2631-1 W_k weighted acceleration (a discrete filter, advanced one sample),
the actuators' hydraulic power and energy, every energy of the balance of SPEC §7
and its residual, the tyres' compression and the lift. The events follow each
gear's touchdown, its first compression (for the shock absorber's efficiency),
bottoming, and the time the aircraft spends with no tyre on the runway.
"""

from __future__ import annotations

import math

from numba import njit

from activegear.constants import ATMOSPHERIC_PRESSURE, GRAVITY
from activegear.model.laws import gas_energy, spring_energy, stop_energy
from activegear.signals.layout import (
    AW_WINDOW, MTVV_TIME, STROKE_DROP, STROKE_DROP_FRACTION, STROKE_MIN, X_AW_N, X_AW_SUM, X_FIRST, X_MS, X_MS_MAX, X_STROKE0,
    C_DRAG, X_PREV_DRAG, X_SPUN,
    C_AW, C_AW2, C_DELTA, C_EDISS, C_EHYD, C_EKIN, C_EPOT, C_ERESID, C_ESPRING, C_FS, C_FT, C_L, C_LIFT, C_N,
    C_POWER, C_RD, C_WACT, C_WGROUND, C_WLIFT,
)
from activegear.sim._columns import (
    LANES, N_WK, P_DP, P_ENERGY0, P_GAS_A, P_GAS_N, P_GAS_P0, P_GAS_V0, P_GRAVITY, P_KS,
    P_KSTOP, P_KT, P_MASS, P_OLEO, P_QC, P_RUNWAY, P_SEAT, P_STROKE, P_TOPOUT, P_TOPOUT_K, P_WK_A, P_WK_B, P_WK_C, P_WK_D, Q_ACT,
    Q_DISS, Q_HYD, Q_LIFT, X_AIRBORNE, X_BOTTOM, X_FMAX, X_PHASE, X_PREV_FS, X_PREV_RD, X_SMAX, X_TOUCHDOWN,
    X_TOUCHED, X_WORK, P_AFT_K, P_AFT_M, P_WHEEL_I, P_WHEELS, Q_AFT, Q_AFT_V, Q_GROUND, Q_OMEGA, P_FORWARD,
    Q_SURGE, Q_SWAY, Q_YAW_RATE, P_YAW_I, P_LAT_K, P_LAT_M, Q_LAT, Q_LAT_V,
)
from activegear.sim._rhs import lift_acceleration


#: A hash of the sources this module's compiled code depends on (see ``_stamp``): numba's cache of
#: this file is renewed only when this file changes. ``python -m activegear.sim._stamp --write``.
SOURCES_STAMP = "2f2be7ca31c17cb4"


@njit(cache=True, inline="always", error_model="numpy")
def _strut_energy(P, j, i, rd, oleo):
    """Energy stored in strut ``i`` of lane ``j`` at stroke ``rd``: spring, end stops and (``oleo``) gas, closed form."""
    k_stop = P[(P_KSTOP + i) * LANES + j]
    elastic = spring_energy(P[(P_KS + i) * LANES + j], rd) + spring_energy(k_stop, max(rd - P[(P_STROKE + i) * LANES + j], 0.0))
    if not oleo:
        return elastic
    has_gas = P[(P_OLEO + i) * LANES + j]
    gas = gas_energy(rd, P[(P_GAS_A + i) * LANES + j], P[(P_GAS_P0 + i) * LANES + j], P[(P_GAS_V0 + i) * LANES + j],
                     P[(P_GAS_N + i) * LANES + j], ATMOSPHERIC_PRESSURE * has_gas)
    stops = stop_energy(k_stop, P[(P_TOPOUT_K + i) * LANES + j], rd, P[(P_STROKE + i) * LANES + j],
                        P[(P_TOPOUT + i) * LANES + j], has_gas)
    return spring_energy(P[(P_KS + i) * LANES + j], rd) + stops + gas


@njit(cache=True, error_model="numpy")
def engineering_channels(P, Y, LATCH, DY, AUX, XF, FILTER, t, m, unilateral, oleo):
    """Fill the engineering rows of ``AUX`` at a sample and advance the comfort filter ``XF`` by one sample.

    ``Y`` holds the state with its energy integrals, ``DY`` its rates at the sample
    (from the channel evaluation) at time ``t``; ``FILTER`` is workspace for the
    filter's next state and input. With ``unilateral`` (the paper's sequential touchdown) a tyre that has
    not met the runway yet stores energy only in compression, as it pushes.
    """
    n_in = N_WK * LANES  # the filter's input row in FILTER
    for j in range(m):
        zdd = DY[6 * LANES + j]
        AUX[C_N * LANES + j] = 1.0 - zdd / GRAVITY
        # the filter starts at rest on the descent's zero acceleration: the jump of the forces at t = 0 (a
        # strut's preload, a tyre's damping) is not a sample of its input, which ramps from 0 over the first step
        FILTER[n_in + j] = 0.0 if t == 0.0 else zdd - P[P_SEAT * LANES + j] * DY[7 * LANES + j]
        AUX[C_AW * LANES + j] = P[P_WK_D * LANES + j] * FILTER[n_in + j]
    for k in range(N_WK):
        for j in range(m):
            AUX[C_AW * LANES + j] += P[(P_WK_C + k) * LANES + j] * XF[k * LANES + j]
            FILTER[k * LANES + j] = P[(P_WK_B + k) * LANES + j] * FILTER[n_in + j]
        for col in range(N_WK):
            for j in range(m):
                FILTER[k * LANES + j] += P[(P_WK_A + N_WK * k + col) * LANES + j] * XF[col * LANES + j]
    for k in range(N_WK):
        for j in range(m):
            XF[k * LANES + j] = FILTER[k * LANES + j]
    for j in range(m):
        aw = AUX[C_AW * LANES + j]
        AUX[C_AW2 * LANES + j] = aw * aw
        kinetic = 0.0
        for k in range(6):
            v = Y[(6 + k) * LANES + j]
            kinetic += 0.5 * P[(P_MASS + k) * LANES + j] * v * v
        g = P[P_GRAVITY * LANES + j]
        potential = -g * (P[P_MASS * LANES + j] * Y[j] + P[(P_MASS + 3) * LANES + j] * Y[3 * LANES + j]
                          + P[(P_MASS + 4) * LANES + j] * Y[4 * LANES + j]
                          + P[(P_MASS + 5) * LANES + j] * Y[5 * LANES + j])
        spring = 0.0
        for i in range(3):
            AUX[(C_POWER + i) * LANES + j] = (P[(P_QC + i) * LANES + j] * abs(AUX[(C_L + i) * LANES + j])
                                              * P[(P_DP + i) * LANES + j])
            AUX[(C_EHYD + i) * LANES + j] = Y[(Q_HYD + i) * LANES + j]
            delta = Y[(3 + i) * LANES + j] - P[(P_RUNWAY + i) * LANES + j]
            AUX[(C_DELTA + i) * LANES + j] = delta
            # a unilateral tyre stores energy only in compression (the physical model's, or one not yet latched)
            pushing_only = (g > 0.0) | (unilateral & (LATCH[i * LANES + j] == 0.0))
            squeeze = max(delta, 0.0) if pushing_only else delta
            spring += spring_energy(P[(P_KT + i) * LANES + j], squeeze)
            spring += _strut_energy(P, j, i, AUX[(C_RD + i) * LANES + j], oleo)
        dissipated = Y[Q_DISS * LANES + j]
        lift = Y[Q_LIFT * LANES + j]
        actuators = Y[Q_ACT * LANES + j]
        AUX[C_EKIN * LANES + j] = kinetic
        AUX[C_EPOT * LANES + j] = potential
        AUX[C_ESPRING * LANES + j] = spring
        AUX[C_EDISS * LANES + j] = dissipated
        AUX[C_WLIFT * LANES + j] = lift
        AUX[C_WACT * LANES + j] = actuators
        AUX[C_ERESID * LANES + j] = P[P_ENERGY0 * LANES + j] - (kinetic + potential + spring + dissipated + lift
                                                                 - actuators)
        AUX[C_LIFT * LANES + j] = lift_acceleration(P, j, t) * P[P_MASS * LANES + j]


@njit(cache=True, error_model="numpy")
def rolling_energy(P, Y, AUX, m):
    """Add the body's surge, the wheels' spin, the axles' fore-aft motion and bending and the runway's work to the
    energy balance.

    After :func:`engineering_channels`, in a landing with a forward speed (SPEC §8), in the frame
    that moves at the touchdown's forward speed ``V``: there the runway moves aft at ``V``, so the
    tyres' drag does the work ``∫ Σ D·V dt`` on the aircraft (``D`` aft along the runway), which the
    body's surge ``u − V``, sway and yaw, the axles' ``u − V − ẋ`` and ``v + ẏ``, the wheels, the bending, the skid
    and the side slip take up.
    """
    for j in range(m):
        surge = Y[Q_SURGE * LANES + j] - P[P_FORWARD * LANES + j]
        kinetic = (spring_energy(P[P_MASS * LANES + j], surge) + spring_energy(P[P_MASS * LANES + j], Y[Q_SWAY * LANES + j])
                   + spring_energy(P[P_YAW_I * LANES + j], Y[Q_YAW_RATE * LANES + j]))
        spring = 0.0
        for i in range(3):
            omega, xd = Y[(Q_OMEGA + i) * LANES + j], Y[(Q_AFT_V + i) * LANES + j]
            kinetic += (spring_energy(P[(P_WHEELS + i) * LANES + j] * P[(P_WHEEL_I + i) * LANES + j], omega)
                        + spring_energy(P[(P_AFT_M + i) * LANES + j], surge - xd)
                        + spring_energy(P[(P_LAT_M + i) * LANES + j], Y[Q_SWAY * LANES + j] + Y[(Q_LAT_V + i) * LANES + j]))
            spring += (spring_energy(P[(P_AFT_K + i) * LANES + j], Y[(Q_AFT + i) * LANES + j])
                       + spring_energy(P[(P_LAT_K + i) * LANES + j], Y[(Q_LAT + i) * LANES + j]))
        ground = Y[Q_GROUND * LANES + j]
        AUX[C_EKIN * LANES + j] += kinetic
        AUX[C_ESPRING * LANES + j] += spring
        AUX[C_WGROUND * LANES + j] = ground
        AUX[C_ERESID * LANES + j] += ground - kinetic - spring


@njit(cache=True, error_model="numpy")
def rolling_events(AUX, EXTRA, t, dt, s, m):
    """The time each wheel has spun up: its drag's first fall through zero from aft (the skid velocity's), between
    samples by linear interpolation; after :func:`events`, in a landing with a forward speed."""
    for j in range(m):
        for i in range(3):
            drag = AUX[(C_DRAG + i) * LANES + j]
            before = EXTRA[(X_PREV_DRAG + i) * LANES + j]
            if s == 0:
                EXTRA[(X_SPUN + i) * LANES + j] = math.inf
            elif before > 0.0 and drag <= 0.0 and EXTRA[(X_SPUN + i) * LANES + j] == math.inf:
                EXTRA[(X_SPUN + i) * LANES + j] = t - dt * drag / (drag - before)
            EXTRA[(X_PREV_DRAG + i) * LANES + j] = drag


@njit(cache=True, error_model="numpy")
def events(P, AUX, EXTRA, t, dt, s, m):
    """Update each landing's events at sample ``s`` (time ``t``): touchdown, first compression, bottoming, airborne, comfort.

    A tyre touches down when it first pushes (``Ft > 0``). Its strut's first
    compression runs from that sample until, once it has used ``STROKE_MIN``, the
    stroke falls more than ``max(STROKE_DROP, STROKE_DROP_FRACTION · stroke used)``
    below its running maximum (so a top-out jitter or a ripple is no maximum). Over it the force is
    integrated over the growth of the running maximum only (trapezoidal rule), and the
    largest force and stroke are kept: ``∫ Fs ds ≤ max Fs · (max s − s_touchdown)``, so the
    efficiency cannot exceed 1. The aircraft is airborne at a sample after the first
    touchdown at which no tyre pushes. Comfort: ``Σ a_w²`` over ``AW_WINDOW`` from the
    first touchdown, and the largest running mean square of ``a_w`` (exponential, time
    constant ``MTVV_TIME``: ISO 2631-1 §6.3.1 Eq. 3).
    """
    decay = math.exp(-dt / MTVV_TIME)
    for j in range(m):
        if s == 0:
            EXTRA[X_FIRST * LANES + j] = math.inf
            for i in range(3):
                EXTRA[(X_PREV_FS + i) * LANES + j] = AUX[(C_FS + i) * LANES + j]
                EXTRA[(X_PREV_RD + i) * LANES + j] = AUX[(C_RD + i) * LANES + j]
        pushing = False
        for i in range(3):
            fs, rd = AUX[(C_FS + i) * LANES + j], AUX[(C_RD + i) * LANES + j]
            fs_prev = EXTRA[(X_PREV_FS + i) * LANES + j]
            phase = EXTRA[(X_PHASE + i) * LANES + j]
            smax = EXTRA[(X_SMAX + i) * LANES + j]
            if phase == 1.0:
                used = smax - EXTRA[(X_STROKE0 + i) * LANES + j]
                if used >= STROKE_MIN and rd < smax - max(STROKE_DROP, STROKE_DROP_FRACTION * used):
                    phase = 2.0  # past the first maximum of the stroke
                else:
                    if rd > smax:
                        EXTRA[(X_WORK + i) * LANES + j] += 0.5 * (fs + fs_prev) * (rd - smax)
                        EXTRA[(X_SMAX + i) * LANES + j] = rd
                    EXTRA[(X_FMAX + i) * LANES + j] = max(EXTRA[(X_FMAX + i) * LANES + j], fs)
            if AUX[(C_FT + i) * LANES + j] > 0.0:
                pushing = True
                if phase == 0.0:
                    phase = 1.0
                    EXTRA[(X_TOUCHDOWN + i) * LANES + j] = t
                    EXTRA[(X_STROKE0 + i) * LANES + j] = rd
                    EXTRA[(X_SMAX + i) * LANES + j] = rd
                    EXTRA[(X_FMAX + i) * LANES + j] = fs
            EXTRA[(X_PHASE + i) * LANES + j] = phase
            if rd > P[(P_STROKE + i) * LANES + j] and EXTRA[(X_BOTTOM + i) * LANES + j] == math.inf:
                EXTRA[(X_BOTTOM + i) * LANES + j] = t
            EXTRA[(X_PREV_FS + i) * LANES + j] = fs
            EXTRA[(X_PREV_RD + i) * LANES + j] = rd
        if EXTRA[X_TOUCHED * LANES + j] > 0.0 and not pushing:
            EXTRA[X_AIRBORNE * LANES + j] += dt
        if pushing:
            EXTRA[X_TOUCHED * LANES + j] = 1.0
            if EXTRA[X_FIRST * LANES + j] == math.inf:
                EXTRA[X_FIRST * LANES + j] = t
        aw2 = AUX[C_AW2 * LANES + j]
        first = EXTRA[X_FIRST * LANES + j]
        if first <= t <= first + AW_WINDOW + 0.5 * dt:  # half a sample: the window's last sample, whatever the rounding
            EXTRA[X_AW_SUM * LANES + j] += aw2
            EXTRA[X_AW_N * LANES + j] += 1.0
        ms = decay * EXTRA[X_MS * LANES + j] + (1.0 - decay) * aw2
        EXTRA[X_MS * LANES + j] = ms
        EXTRA[X_MS_MAX * LANES + j] = max(EXTRA[X_MS_MAX * LANES + j], ms)
