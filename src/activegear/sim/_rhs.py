"""Compiled right-hand side of the touchdown equations for a group of lanes (numba only).

Per design the state is ``y = [q (6), q̇ (6)]`` and, with engineering measures, the
integrals of the dissipated power, the power absorbed by lift, the actuators' power
and their hydraulic power (rows ``Q_*`` of ``_columns``). The actuator's derivative
term makes the valve displacement ``l`` depend on the relative acceleration, which
depends on the actuator force: at every right-hand-side evaluation the three valve
displacements are found by Newton's method on

    R(l) = l - sat_l(kp*rv + ki*rd + kd*(a0 - A f(l))) = 0,

where ``a0`` is the relative strut acceleration without actuator force and
``A = B M⁻¹ Bᵀ``. Its Jacobian ``I + diag(kd) A diag(f')`` is never singular
for non-negative gains, so the root is unique; Newton is warm-started from the
previous evaluation and converges in one to three iterations. The lanes take
their first steps together; the few still searching finish one at a time.

Two sets of kinematics feed it: the paper's (bilateral linear tyres, no gravity;
with sequential touchdown a tyre pushes only until it first meets the runway) and
the physical touchdown of SPEC §7 (gravity, decaying lift, unilateral tyres with
damping, end stops, oleo-pneumatic struts). Every loop runs over the lanes without
calls or branches that depend on the lane, so that it compiles to SIMD code.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from activegear.constants import ATMOSPHERIC_PRESSURE
from activegear.model.laws import (
    actuator_force, bottom_stop_force, clip, damper_power, friction_force, gas_force, lift_factor, linear_strut_force,
    hermite, linear_tyre_force, orifice_force, top_out_force, tyre_drag, tyre_force, wheel_torque, cornering_force,
)
from activegear.signals.layout import (
    C_AFT, C_DRAG, C_F, C_LAT, C_FLOW, C_FS, C_FT, C_L, C_Q, C_QD, C_QDD, C_RA, C_RD, C_RV, C_WHEEL, C_SIDE,
)
from activegear.sim._columns import (
    KIN_FP, KIN_FT, KIN_LIFT, KIN_PD, KIN_RD, KIN_ROWS, KIN_RV, KIN_U, LANES, N_PIN, N_Q, N_WK, P_B, P_C1, P_C2, P_CS,
    P_CT, P_DP, P_FMAX, P_FRICTION, P_FRICTION_V, P_GAS_A, P_GAS_N, P_GAS_P0, P_GAS_V0, P_GRAVITY, P_KAPPA, P_KD,
    P_KI, P_KP, P_KS, P_KSTOP, P_KT, P_LIFT, P_LIFT_END, P_LIFT_START, P_LIFT_T, P_LMAX, P_LOOP, P_MASS, P_MINV,
    P_OLEO, P_ORIFICE, P_PIN_A, P_PIN_D, P_PIN_K, P_PIN_X, P_QC, P_REBOUND, P_RUNWAY, P_STROKE, P_TOPOUT, P_TOPOUT_C, P_TOPOUT_K, Q_ACT, Q_DISS, Q_HYD,
    Q_LIFT, P_AFT_C, P_AFT_K, P_AFT_M, P_FORWARD, P_MU, P_ROLL_R, P_SKID_V, P_WHEEL_I, P_WHEELS, Q_AFT, Q_AFT_V,
    Q_GROUND, Q_OMEGA, P_BRAKE, P_ROLL_RES, P_ARM, Q_SURGE, KIN_PITCH, KIN_DRAG, KIN_SKID, P_CORNER, P_YAW_I, Q_SWAY,
    Q_YAW, Q_YAW_RATE, KIN_SIDE, KIN_SLIP, KIN_ROLL, KIN_YAW, P_LAT_C, P_LAT_K, P_LAT_M, Q_LAT, Q_LAT_V,
)

#: A hash of the sources this module's compiled code depends on (see ``_stamp``): numba's cache of
#: this file is renewed only when this file changes. ``python -m activegear.sim._stamp --write``.
SOURCES_STAMP = "a2bf1f829cfc9231"

NEWTON_MAXIT = 40
#: Newton passes over all lanes; lanes still searching after them finish one by one.
NEWTON_PASSES = 2

# Newton state of a lane (row N_ST of the Newton array)
SEARCHING = 0.0
CONVERGED = 1.0
BACKTRACK = 2.0  # the full step did not reduce the residual: finish with a line search
FAILED = 3.0

# Workspace arrays (rows x LANES, flat), in the tuple made by workspace().
WORK_KIN = 0     # KIN_ROWS: the rows KIN_* of _columns
WORK_NEWTON = 1  # the Newton state, rows N_*: one array, so that the compiler need not check it against others
WORK_FAIL = 2    # 1: 1 where the right-hand side failed
WORK_FILTER = 3  # N_WK + 1: the comfort filter's next state and its input
N_T = 0      # 3: trial valve displacement
N_D = 3      # 3: Newton step from the current iterate
N_NORM = 6   # 1: squared loop residual at the current iterate
N_ST = 7     # 1: SEARCHING, CONVERGED, BACKTRACK or FAILED
N_NIT = 8    # 1: Newton steps taken
N_ROWS = 9


@njit(cache=True, inline="always", error_model="numpy")
def _body(P, j, first, stride, x0, x1, x2):
    """Product with the body columns of ``B`` in lane ``j``: ``Σ_k B[first + k*stride] x_k``.

    ``(first, stride) = (3*i, 1)`` gives row ``i`` of ``B[:, :3] @ x`` (a strut's
    travel from the body motion); ``(k, 3)`` gives row ``k`` of ``B[:, :3]ᵀ @ x``
    (a body coordinate's share of the strut forces).
    """
    return (P[(P_B + first) * LANES + j] * x0 + P[(P_B + first + stride) * LANES + j] * x1
            + P[(P_B + first + 2 * stride) * LANES + j] * x2)


@njit(cache=True, inline="always", error_model="numpy")
def _strut_motion(P, Y, j):
    """Travel and velocity of the three struts of lane ``j``: ``rd = B q``, the body's drop at each strut top less
    its gear's, and ``rv = B q̇``."""
    z, th, ph = Y[j], Y[LANES + j], Y[2 * LANES + j]
    zd, thd, phd = Y[6 * LANES + j], Y[7 * LANES + j], Y[8 * LANES + j]
    return (_body(P, j, 0, 1, z, th, ph) - Y[3 * LANES + j], _body(P, j, 3, 1, z, th, ph) - Y[4 * LANES + j],
            _body(P, j, 6, 1, z, th, ph) - Y[5 * LANES + j], _body(P, j, 0, 1, zd, thd, phd) - Y[9 * LANES + j],
            _body(P, j, 3, 1, zd, thd, phd) - Y[10 * LANES + j], _body(P, j, 6, 1, zd, thd, phd) - Y[11 * LANES + j])


@njit(cache=True, inline="always", error_model="numpy")
def _passive_loop(P, j, fp0, fp1, fp2, ft0, ft1, ft2):
    """a0 = -A fp + ft / m: the struts' relative accelerations under the passive strut and tyre forces alone."""
    a00 = (-(P[(P_LOOP + 0) * LANES + j] * fp0 + P[(P_LOOP + 1) * LANES + j] * fp1
             + P[(P_LOOP + 2) * LANES + j] * fp2) + ft0 * P[(P_MINV + 3) * LANES + j])
    a01 = (-(P[(P_LOOP + 3) * LANES + j] * fp0 + P[(P_LOOP + 4) * LANES + j] * fp1
             + P[(P_LOOP + 5) * LANES + j] * fp2) + ft1 * P[(P_MINV + 4) * LANES + j])
    a02 = (-(P[(P_LOOP + 6) * LANES + j] * fp0 + P[(P_LOOP + 7) * LANES + j] * fp1
             + P[(P_LOOP + 8) * LANES + j] * fp2) + ft2 * P[(P_MINV + 5) * LANES + j])
    return a00, a01, a02


@njit(cache=True, inline="always", error_model="numpy")
def _store_kinematics(P, KIN, j, rd0, rd1, rd2, rv0, rv1, rv2, fp0, fp1, fp2, ft0, ft1, ft2, a00, a01, a02):
    """A lane's travel, velocity, passive forces and its PID command without the loop term, into ``KIN``."""
    KIN[KIN_RD * LANES + j], KIN[(KIN_RD + 1) * LANES + j], KIN[(KIN_RD + 2) * LANES + j] = rd0, rd1, rd2
    KIN[KIN_RV * LANES + j], KIN[(KIN_RV + 1) * LANES + j], KIN[(KIN_RV + 2) * LANES + j] = rv0, rv1, rv2
    KIN[KIN_FP * LANES + j], KIN[(KIN_FP + 1) * LANES + j], KIN[(KIN_FP + 2) * LANES + j] = fp0, fp1, fp2
    KIN[KIN_FT * LANES + j], KIN[(KIN_FT + 1) * LANES + j], KIN[(KIN_FT + 2) * LANES + j] = ft0, ft1, ft2
    KIN[KIN_U * LANES + j] = (P[(P_KP + 0) * LANES + j] * rv0 + P[(P_KI + 0) * LANES + j] * rd0
                              + P[(P_KD + 0) * LANES + j] * a00)
    KIN[(KIN_U + 1) * LANES + j] = (P[(P_KP + 1) * LANES + j] * rv1 + P[(P_KI + 1) * LANES + j] * rd1
                                    + P[(P_KD + 1) * LANES + j] * a01)
    KIN[(KIN_U + 2) * LANES + j] = (P[(P_KP + 2) * LANES + j] * rv2 + P[(P_KI + 2) * LANES + j] * rd2
                                    + P[(P_KD + 2) * LANES + j] * a02)


@njit(cache=True, error_model="numpy")
def workspace():
    """One thread's workspace arrays (see ``WORK_*``)."""
    return (np.zeros(KIN_ROWS * LANES), np.zeros(N_ROWS * LANES), np.zeros(LANES), np.zeros((N_WK + 1) * LANES))


@njit(cache=True, error_model="numpy")
def _kinematics(P, Y, LATCH, KIN, m, unilateral):
    """Strut travel and velocity, passive strut and tyre forces, PID command without the loop term."""
    for j in range(m):
        rd0, rd1, rd2, rv0, rv1, rv2 = _strut_motion(P, Y, j)
        fp0 = linear_strut_force(P[(P_KS + 0) * LANES + j], P[(P_CS + 0) * LANES + j], rd0, rv0)[0]
        fp1 = linear_strut_force(P[(P_KS + 1) * LANES + j], P[(P_CS + 1) * LANES + j], rd1, rv1)[0]
        fp2 = linear_strut_force(P[(P_KS + 2) * LANES + j], P[(P_CS + 2) * LANES + j], rd2, rv2)[0]
        c0 = Y[3 * LANES + j] - P[(P_RUNWAY + 0) * LANES + j]
        c1 = Y[4 * LANES + j] - P[(P_RUNWAY + 1) * LANES + j]
        c2 = Y[5 * LANES + j] - P[(P_RUNWAY + 2) * LANES + j]
        if unilateral:
            # before a tyre has met the runway it only pushes
            c0 = max(c0, 0.0) if LATCH[j] == 0.0 else c0
            c1 = max(c1, 0.0) if LATCH[LANES + j] == 0.0 else c1
            c2 = max(c2, 0.0) if LATCH[2 * LANES + j] == 0.0 else c2
        ft0 = linear_tyre_force(P[(P_KT + 0) * LANES + j], c0)
        ft1 = linear_tyre_force(P[(P_KT + 1) * LANES + j], c1)
        ft2 = linear_tyre_force(P[(P_KT + 2) * LANES + j], c2)
        a00, a01, a02 = _passive_loop(P, j, fp0, fp1, fp2, ft0, ft1, ft2)
        _store_kinematics(P, KIN, j, rd0, rd1, rd2, rv0, rv1, rv2, fp0, fp1, fp2, ft0, ft1, ft2, a00, a01, a02)


@njit(cache=True, inline="always", error_model="numpy")
def lift_acceleration(P, j, t):
    """Lift on the body of lane ``j`` at time ``t``, per unit body mass: ``λ(t)·weight/M`` [m/s²] (SPEC §7)."""
    return (lift_factor(t, P[P_LIFT_T * LANES + j], P[P_LIFT_START * LANES + j], P[P_LIFT_END * LANES + j])
            * P[P_LIFT * LANES + j])


@njit(cache=True, inline="always", error_model="numpy")
def _pin_area(P, j, i, s):
    """The orifice area [m²] that strut ``i``'s metering pin leaves at stroke ``s`` (PCHIP; end values outside).

    The interval holding ``s`` is found by a binary search of four unrolled steps over the 16 points,
    without a branch or an inner loop, so that the loop over lanes stays SIMD; its cubic is evaluated
    once. The padding repeats the last point, so the search never stops inside it.
    """
    x, a, d = (P_PIN_X + i * N_PIN) * LANES + j, (P_PIN_A + i * N_PIN) * LANES + j, (P_PIN_D + i * N_PIN) * LANES + j
    k = 0  # the largest k with x_k <= s
    k = k + 8 if s >= P[x + (k + 8) * LANES] else k
    k = k + 4 if s >= P[x + (k + 4) * LANES] else k
    k = k + 2 if s >= P[x + (k + 2) * LANES] else k
    k = k + 1 if s >= P[x + (k + 1) * LANES] else k
    last = N_PIN - 1
    inside = (s >= P[x]) & (s < P[x + last * LANES])
    k = min(k, last - 1)
    lo, hi = k * LANES, (k + 1) * LANES
    outside = P[a] if s < P[x] else P[a + last * LANES]
    return hermite(s, P[x + lo], P[x + hi], P[a + lo], P[a + hi], P[d + lo], P[d + hi]) if inside else outside


@njit(cache=True, inline="always", error_model="numpy")
def _strut_force(P, j, i, rd, rv, oleo):
    """Force of strut ``i`` of lane ``j`` without its actuator, and the power it dissipates (physical model).

    Linear part ``ks·rd + cs·rv``, an end stop past the stroke and, in a group with
    oleo struts (``oleo``, the same for every lane), the polytropic gas spring, the
    orifice ``c·ṡ|ṡ|`` (compression or rebound area; a metering pin's area along the stroke in
    compression), seal friction
    ``μ·|gas force|·tanh(ṡ/v_ε)`` and the top-out stop at full extension of SPEC §7, which
    carries the preload (``laws.top_out_force``).
    A linear strut of such a group carries zero gas area and unit gas volume, so its
    oleo terms vanish without a branch.
    """
    ks, cs = P[(P_KS + i) * LANES + j], P[(P_CS + i) * LANES + j]
    k_stop = P[(P_KSTOP + i) * LANES + j]
    linear, dissipated = linear_strut_force(ks, cs, rd, rv)
    if not oleo:
        return linear + bottom_stop_force(k_stop, rd, P[(P_STROKE + i) * LANES + j]), dissipated
    has_gas = P[(P_OLEO + i) * LANES + j]
    gas = gas_force(rd, P[(P_GAS_A + i) * LANES + j], P[(P_GAS_P0 + i) * LANES + j], P[(P_GAS_V0 + i) * LANES + j],
                    P[(P_GAS_N + i) * LANES + j], ATMOSPHERIC_PRESSURE * has_gas)
    # a metering pin sets the compression orifice's area along the stroke
    pin, area = P[(P_PIN_K + i) * LANES + j], _pin_area(P, j, i, rd)
    compression = pin / (area * area) if pin > 0.0 else P[(P_ORIFICE + i) * LANES + j]
    orifice, orifice_power = orifice_force(compression, P[(P_REBOUND + i) * LANES + j], rv)
    friction, friction_power = friction_force(P[(P_FRICTION + i) * LANES + j], P[(P_FRICTION_V + i) * LANES + j],
                                              gas, rv)
    top, top_power = top_out_force(P[(P_TOPOUT_K + i) * LANES + j], P[(P_TOPOUT_C + i) * LANES + j], rd, rv,
                                   P[(P_TOPOUT + i) * LANES + j])
    force = (linear + gas + orifice + friction + bottom_stop_force(k_stop, rd, P[(P_STROKE + i) * LANES + j])
             - has_gas * top)
    return force, dissipated + orifice_power + friction_power + has_gas * top_power


@njit(cache=True, inline="always", error_model="numpy")
def _tyre_force(P, Y, j, i):
    """Unilateral tyre ``i`` of lane ``j`` (physical model): its force and the power its damping dissipates."""
    return tyre_force(P[(P_KT + i) * LANES + j], P[(P_CT + i) * LANES + j],
                      Y[(3 + i) * LANES + j] - P[(P_RUNWAY + i) * LANES + j], Y[(9 + i) * LANES + j])


@njit(cache=True, inline="always", error_model="numpy")
def _physical_lane(P, Y, KIN, j, oleo, t):
    """Lane ``j`` of :func:`_kinematics_physical` at its own time ``t``."""
    rd0, rd1, rd2, rv0, rv1, rv2 = _strut_motion(P, Y, j)
    fp0, pd0 = _strut_force(P, j, 0, rd0, rv0, oleo)
    fp1, pd1 = _strut_force(P, j, 1, rd1, rv1, oleo)
    fp2, pd2 = _strut_force(P, j, 2, rd2, rv2, oleo)
    ft0, pt0 = _tyre_force(P, Y, j, 0)
    ft1, pt1 = _tyre_force(P, Y, j, 1)
    ft2, pt2 = _tyre_force(P, Y, j, 2)
    lift = lift_acceleration(P, j, t)
    g = P[P_GRAVITY * LANES + j]
    body = g - lift  # the body's acceleration from gravity and lift alone
    # gravity and lift on top of the passive forces (the same sums, in the same order)
    a00, a01, a02 = _passive_loop(P, j, fp0, fp1, fp2, ft0, ft1, ft2)
    a00 = a00 + P[(P_B + 0) * LANES + j] * body - g
    a01 = a01 + P[(P_B + 3) * LANES + j] * body - g
    a02 = a02 + P[(P_B + 6) * LANES + j] * body - g
    KIN[KIN_PD * LANES + j] = pd0 + pd1 + pd2 + pt0 + pt1 + pt2
    KIN[KIN_LIFT * LANES + j] = lift
    _store_kinematics(P, KIN, j, rd0, rd1, rd2, rv0, rv1, rv2, fp0, fp1, fp2, ft0, ft1, ft2, a00, a01, a02)


@njit(cache=True, error_model="numpy")
def _kinematics_physical(P, Y, KIN, m, oleo, t0, frac, STEP):
    """The physical touchdown's strut and tyre forces, lift, dissipated power and PID command (SPEC §7).

    The lift at the lane's own time ``t0 + frac·h`` is ``λ(t)`` times the weight;
    gravity and lift enter the relative acceleration ``a0`` of the loop. ``oleo`` is
    decided here, outside the loop over lanes, with a constant inside each loop: a
    loop that tested it per lane was vectorized with the oleo terms (gas, orifice,
    friction) computed for every lane and discarded for linear struts, 1.8x slower.
    """
    if oleo:
        for j in range(m):
            _physical_lane(P, Y, KIN, j, True, t0 + frac * STEP[j])
    else:
        for j in range(m):
            _physical_lane(P, Y, KIN, j, False, t0 + frac * STEP[j])


@njit(cache=True, error_model="numpy")
def _restart(LW, NEWT, m):
    """Put every lane's iterate in its trial, SEARCHING, with no steps taken."""
    for j in range(m):
        for k in range(3):
            NEWT[(N_T + k) * LANES + j] = LW[k * LANES + j]
        NEWT[N_ST * LANES + j] = SEARCHING
        NEWT[N_NIT * LANES + j] = 0.0


@njit(cache=True, error_model="numpy")
def _newton_pass(P, KIN, LW, NEWT, m, force, count):
    """One Newton iteration of the algebraic loop for every SEARCHING lane; returns how many still search.

    The residual ``R(x) = x - sat(u - kd A f(x))`` and its Jacobian are evaluated
    at the trial ``x = T``. A trial that does not bring the squared residual below
    ``NORM`` (unless ``force``) leaves its lane to BACKTRACK; otherwise it becomes
    the iterate (and ``count`` is added to the steps taken). To start from the
    iterate, put it in ``T`` and ``force`` it with ``count = 0``. From the iterate the
    Newton step ``D`` gives the next trial ``T``. A step within the tolerance is
    taken and the lane has CONVERGED: Newton's error after the step is below
    ``kappa*|D|²`` (kappa = max c2/c1), so a small enough step is final without
    another residual evaluation.

    ``f = c1 x + c2 x|x|`` is held at the force limit (slope 0 there); a command
    beyond the valve limit does not depend on ``x``. Limits are selects rather
    than calls, so that the loop over lanes compiles to SIMD code.
    """
    searching = 0
    for j in range(m):
        l0, l1, l2 = NEWT[(N_T + 0) * LANES + j], NEWT[(N_T + 1) * LANES + j], NEWT[(N_T + 2) * LANES + j]
        g0, s0 = actuator_force(P[(P_C1 + 0) * LANES + j], P[(P_C2 + 0) * LANES + j], P[(P_FMAX + 0) * LANES + j], l0)
        g1, s1 = actuator_force(P[(P_C1 + 1) * LANES + j], P[(P_C2 + 1) * LANES + j], P[(P_FMAX + 1) * LANES + j], l1)
        g2, s2 = actuator_force(P[(P_C1 + 2) * LANES + j], P[(P_C2 + 2) * LANES + j], P[(P_FMAX + 2) * LANES + j], l2)
        kd0, kd1, kd2 = P[(P_KD + 0) * LANES + j], P[(P_KD + 1) * LANES + j], P[(P_KD + 2) * LANES + j]
        a0, a1, a2 = P[(P_LOOP + 0) * LANES + j], P[(P_LOOP + 1) * LANES + j], P[(P_LOOP + 2) * LANES + j]
        a3, a4, a5 = P[(P_LOOP + 3) * LANES + j], P[(P_LOOP + 4) * LANES + j], P[(P_LOOP + 5) * LANES + j]
        a6, a7, a8 = P[(P_LOOP + 6) * LANES + j], P[(P_LOOP + 7) * LANES + j], P[(P_LOOP + 8) * LANES + j]
        v0 = KIN[KIN_U * LANES + j] - kd0 * (a0 * g0 + a1 * g1 + a2 * g2)
        v1 = KIN[(KIN_U + 1) * LANES + j] - kd1 * (a3 * g0 + a4 * g1 + a5 * g2)
        v2 = KIN[(KIN_U + 2) * LANES + j] - kd2 * (a6 * g0 + a7 * g1 + a8 * g2)
        # rows whose command is limited do not depend on x
        lim = P[(P_LMAX + 0) * LANES + j]
        o0 = abs(v0) > lim
        v0 = clip(v0, lim)
        lim = P[(P_LMAX + 1) * LANES + j]
        o1 = abs(v1) > lim
        v1 = clip(v1, lim)
        lim = P[(P_LMAX + 2) * LANES + j]
        o2 = abs(v2) > lim
        v2 = clip(v2, lim)
        kd0 = 0.0 if o0 else kd0
        kd1 = 0.0 if o1 else kd1
        kd2 = 0.0 if o2 else kd2
        smooth = (s0 > 0.0) & (s1 > 0.0) & (s2 > 0.0) & (not (o0 | o1 | o2))
        r0, r1, r2 = l0 - v0, l1 - v1, l2 - v2
        j00, j01, j02 = 1.0 + kd0 * a0 * s0, kd0 * a1 * s1, kd0 * a2 * s2
        j10, j11, j12 = kd1 * a3 * s0, 1.0 + kd1 * a4 * s1, kd1 * a5 * s2
        j20, j21, j22 = kd2 * a6 * s0, kd2 * a7 * s1, 1.0 + kd2 * a8 * s2
        norm = r0 * r0 + r1 * r1 + r2 * r2
        open_ = NEWT[N_ST * LANES + j] == SEARCHING
        # the trial becomes the iterate if it reduces the residual
        better = (norm < NEWT[N_NORM * LANES + j]) | force
        finite = math.isfinite(l0) & math.isfinite(l1) & math.isfinite(l2)
        NEWT[N_ST * LANES + j] = ((SEARCHING if finite else FAILED) if better else BACKTRACK) if open_ else NEWT[N_ST * LANES + j]
        step = open_ & better
        NEWT[N_NIT * LANES + j] += count if step else 0.0
        LW[j] = l0 if step else LW[j]
        LW[LANES + j] = l1 if step else LW[LANES + j]
        LW[2 * LANES + j] = l2 if step else LW[2 * LANES + j]
        open_ = step & finite
        i00 = j11 * j22 - j12 * j21
        i01 = j02 * j21 - j01 * j22
        i02 = j01 * j12 - j02 * j11
        i10 = j12 * j20 - j10 * j22
        i11 = j00 * j22 - j02 * j20
        i12 = j02 * j10 - j00 * j12
        i20 = j10 * j21 - j11 * j20
        i21 = j01 * j20 - j00 * j21
        i22 = j00 * j11 - j01 * j10
        det = j00 * i00 + j01 * i10 + j02 * i20
        d0 = (i00 * r0 + i01 * r1 + i02 * r2) / det
        d1 = (i10 * r0 + i11 * r1 + i12 * r2) / det
        d2 = (i20 * r0 + i21 * r1 + i22 * r2) / det
        tol = 1e-10 * (1.0 + abs(l0) + abs(l1) + abs(l2))
        dmax = max(abs(d0), abs(d1), abs(d2))
        done = (dmax <= tol) | (smooth & (P[P_KAPPA * LANES + j] * dmax * dmax <= tol))
        take = open_ & done
        t0, t1, t2 = l0 - d0, l1 - d1, l2 - d2
        LW[j] = t0 if take else LW[j]
        LW[LANES + j] = t1 if take else LW[LANES + j]
        LW[2 * LANES + j] = t2 if take else LW[2 * LANES + j]
        NEWT[N_ST * LANES + j] = CONVERGED if take else NEWT[N_ST * LANES + j]
        NEWT[(N_T + 0) * LANES + j] = t0 if open_ else NEWT[(N_T + 0) * LANES + j]
        NEWT[(N_T + 1) * LANES + j] = t1 if open_ else NEWT[(N_T + 1) * LANES + j]
        NEWT[(N_T + 2) * LANES + j] = t2 if open_ else NEWT[(N_T + 2) * LANES + j]
        NEWT[(N_D + 0) * LANES + j] = d0 if open_ else NEWT[(N_D + 0) * LANES + j]
        NEWT[(N_D + 1) * LANES + j] = d1 if open_ else NEWT[(N_D + 1) * LANES + j]
        NEWT[(N_D + 2) * LANES + j] = d2 if open_ else NEWT[(N_D + 2) * LANES + j]
        NEWT[N_NORM * LANES + j] = norm if open_ else NEWT[N_NORM * LANES + j]
        searching += 1 if (open_ & (not done)) else 0
    return searching


@njit(cache=True, error_model="numpy")
def _newton_lane(P, KIN, LW, NEWT, j, maxit):
    """Solve lane ``j``'s loop on its own from its last iterate, with backtracking; True if it converged.

    Restarting from the iterate repeats the step that the lockstep passes
    computed, then goes on as a one-design solver would, so the result does not
    depend on the other lanes. (``A[j:]`` is lane ``j`` as lane 0.)
    """
    P, KIN, LW, NEWT = P[j:], KIN[j:], LW[j:], NEWT[j:]
    _restart(LW, NEWT, 1)
    _newton_pass(P, KIN, LW, NEWT, 1, True, 0.0)
    while NEWT[N_ST * LANES] == SEARCHING and NEWT[N_NIT * LANES] < maxit:
        # backtrack while the residual does not decrease (limits make it piecewise smooth)
        alpha = 1.0
        while True:
            for k in range(3):
                NEWT[(N_T + k) * LANES] = LW[k * LANES] - alpha * NEWT[(N_D + k) * LANES]
            _newton_pass(P, KIN, LW, NEWT, 1, alpha < 1e-6, 1.0)
            if NEWT[N_ST * LANES] != BACKTRACK:
                break
            NEWT[N_ST * LANES] = SEARCHING
            alpha *= 0.5
    return NEWT[N_ST * LANES] == CONVERGED


@njit(cache=True, error_model="numpy")
def _energy_rates(P, KIN, LW, Y, DY, m, active, physical):
    """The power rows of the energy integrals: dissipated, absorbed by lift, done by the actuators, hydraulic."""
    for j in range(m):
        rv0, rv1, rv2 = KIN[KIN_RV * LANES + j], KIN[(KIN_RV + 1) * LANES + j], KIN[(KIN_RV + 2) * LANES + j]
        l0, l1, l2 = (LW[j], LW[LANES + j], LW[2 * LANES + j]) if active else (0.0, 0.0, 0.0)
        f0 = actuator_force(P[(P_C1 + 0) * LANES + j], P[(P_C2 + 0) * LANES + j], P[(P_FMAX + 0) * LANES + j], l0)[0]
        f1 = actuator_force(P[(P_C1 + 1) * LANES + j], P[(P_C2 + 1) * LANES + j], P[(P_FMAX + 1) * LANES + j], l1)[0]
        f2 = actuator_force(P[(P_C1 + 2) * LANES + j], P[(P_C2 + 2) * LANES + j], P[(P_FMAX + 2) * LANES + j], l2)[0]
        # the paper's struts dissipate in their dampers only; the physical kinematics worked out its own
        paper = (damper_power(P[P_CS * LANES + j], rv0) + damper_power(P[(P_CS + 1) * LANES + j], rv1)
                 + damper_power(P[(P_CS + 2) * LANES + j], rv2))
        DY[Q_DISS * LANES + j] = KIN[KIN_PD * LANES + j] if physical else paper
        lift = KIN[KIN_LIFT * LANES + j] if physical else 0.0
        DY[Q_LIFT * LANES + j] = lift * P[P_MASS * LANES + j] * Y[6 * LANES + j]
        DY[Q_ACT * LANES + j] = -(f0 * rv0 + f1 * rv1 + f2 * rv2)
        DY[Q_HYD * LANES + j] = P[P_QC * LANES + j] * abs(l0) * P[P_DP * LANES + j]
        DY[(Q_HYD + 1) * LANES + j] = P[(P_QC + 1) * LANES + j] * abs(l1) * P[(P_DP + 1) * LANES + j]
        DY[(Q_HYD + 2) * LANES + j] = P[(P_QC + 2) * LANES + j] * abs(l2) * P[(P_DP + 2) * LANES + j]


@njit(cache=True, error_model="numpy")
def _forces(P, KIN, LW, Y, DY, AUX, m, active, physical, energy, with_aux):
    """``DY`` from the actuator forces at the solved valve displacements (with ``with_aux``, forces into ``AUX``).

    The physical model adds gravity on every mass and lift on the body; with
    ``energy`` the power rows of the energy integrals (``Q_*``) are filled too.
    """
    for j in range(m):
        l0 = 0.0
        l1 = 0.0
        l2 = 0.0
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        if active:
            l0, l1, l2 = LW[j], LW[LANES + j], LW[2 * LANES + j]
            f0 = actuator_force(P[(P_C1 + 0) * LANES + j], P[(P_C2 + 0) * LANES + j], P[(P_FMAX + 0) * LANES + j], l0)[0]
            f1 = actuator_force(P[(P_C1 + 1) * LANES + j], P[(P_C2 + 1) * LANES + j], P[(P_FMAX + 1) * LANES + j], l1)[0]
            f2 = actuator_force(P[(P_C1 + 2) * LANES + j], P[(P_C2 + 2) * LANES + j], P[(P_FMAX + 2) * LANES + j], l2)[0]
        fs0 = KIN[KIN_FP * LANES + j] + f0
        fs1 = KIN[(KIN_FP + 1) * LANES + j] + f1
        fs2 = KIN[(KIN_FP + 2) * LANES + j] + f2
        # equations of motion: diag(M) q̈ = -Bᵀ Fs - [0, 0, 0, Ft]
        for k in range(6):
            DY[k * LANES + j] = Y[(6 + k) * LANES + j]
        DY[6 * LANES + j] = -_body(P, j, 0, 3, fs0, fs1, fs2) * P[(P_MINV + 0) * LANES + j]
        DY[7 * LANES + j] = -_body(P, j, 1, 3, fs0, fs1, fs2) * P[(P_MINV + 1) * LANES + j]
        DY[8 * LANES + j] = -_body(P, j, 2, 3, fs0, fs1, fs2) * P[(P_MINV + 2) * LANES + j]
        DY[9 * LANES + j] = (fs0 - KIN[KIN_FT * LANES + j]) * P[(P_MINV + 3) * LANES + j]
        DY[10 * LANES + j] = (fs1 - KIN[(KIN_FT + 1) * LANES + j]) * P[(P_MINV + 4) * LANES + j]
        DY[11 * LANES + j] = (fs2 - KIN[(KIN_FT + 2) * LANES + j]) * P[(P_MINV + 5) * LANES + j]
        if with_aux:
            AUX[(C_FS + 0) * LANES + j] = fs0
            AUX[(C_FS + 1) * LANES + j] = fs1
            AUX[(C_FS + 2) * LANES + j] = fs2
            AUX[(C_F + 0) * LANES + j] = f0
            AUX[(C_F + 1) * LANES + j] = f1
            AUX[(C_F + 2) * LANES + j] = f2
            AUX[(C_L + 0) * LANES + j] = l0
            AUX[(C_L + 1) * LANES + j] = l1
            AUX[(C_L + 2) * LANES + j] = l2
    if energy:
        _energy_rates(P, KIN, LW, Y, DY, m, active, physical)
    if physical:  # gravity on every mass, lift on the body
        for j in range(m):
            g = P[P_GRAVITY * LANES + j]
            DY[6 * LANES + j] += g - KIN[KIN_LIFT * LANES + j]
            DY[9 * LANES + j] += g
            DY[10 * LANES + j] += g
            DY[11 * LANES + j] += g


@njit(cache=True, error_model="numpy")
def _ground_loads(P, Y, KIN, m, active):
    """The tyres' drag and side forces (SPEC §8) and their moments about the centre of gravity, before the actuators'
    loop.

    The contact of gear ``i`` (at ``x_i`` ahead of the centre of gravity, ``y_i`` to the right, the
    runway ``h`` below) moves over the runway at ``v_x = u − ẋ + h·θ̇ − y_i·ψ̇`` forward and
    ``v_y = v + ẏ + x_i·ψ̇ − h·φ̇`` sideways (the body's forward speed ``u`` less the axle's aft rate, its
    sideways speed ``v`` and the axle's lateral rate ``ẏ``, yaw ``ψ``, pitch and roll rates); along the wheel, heading ``ψ``, that is
    ``v_a = v_x + ψ·v_y`` and across it ``v_c = v_y − ψ·v_x``. The skid velocity ``v_a − ω·r`` gives the
    drag ``D`` (``laws.tyre_drag``) aft along the wheel, the slip angle ``atan(v_c/v_a)`` the side force
    ``F`` (``laws.cornering_force``) across it: on the aircraft ``F_x = −D − ψ·F`` forward and
    ``F_y = F − ψ·D`` to the right. The pitch acceleration ``h·Σ F_x/I_θ`` (nose down under drag), the roll
    ``−h·Σ F_y/I_φ`` are known before the loop and enter the active struts' derivative term; the
    yaw ``Σ (x_i·F_y − y_i·F_x)/I_ψ`` is stored for :func:`_rolling`.
    """
    for j in range(m):
        mu, scale = P[P_MU * LANES + j], P[P_SKID_V * LANES + j]
        arm = P[P_ARM * LANES + j]
        u, v, psi, rate = (Y[Q_SURGE * LANES + j], Y[Q_SWAY * LANES + j], Y[Q_YAW * LANES + j],
                           Y[Q_YAW_RATE * LANES + j])
        pitching, rolling = arm * Y[7 * LANES + j], arm * Y[8 * LANES + j]
        fx_sum = 0.0
        fy_sum = 0.0
        yaw = 0.0
        for i in range(3):
            x_i, y_i = -P[(P_B + 3 * i + 1) * LANES + j], P[(P_B + 3 * i + 2) * LANES + j]
            vx = u - Y[(Q_AFT_V + i) * LANES + j] + pitching - y_i * rate
            vy = v + Y[(Q_LAT_V + i) * LANES + j] + x_i * rate - rolling
            along, across = vx + psi * vy, vy - psi * vx
            skid = along - Y[(Q_OMEGA + i) * LANES + j] * P[(P_ROLL_R + i) * LANES + j]
            vertical = KIN[(KIN_FT + i) * LANES + j]
            drag = tyre_drag(mu, scale, vertical, skid)[0]
            side = cornering_force(mu, P[(P_CORNER + i) * LANES + j], vertical, math.atan2(across, along))
            KIN[(KIN_DRAG + i) * LANES + j] = drag
            KIN[(KIN_SKID + i) * LANES + j] = skid
            KIN[(KIN_SIDE + i) * LANES + j] = side
            KIN[(KIN_SLIP + i) * LANES + j] = across
            fx, fy = -drag - psi * side, side - psi * drag
            fx_sum += fx
            fy_sum += fy
            yaw += x_i * fy - y_i * fx
        pitch = arm * fx_sum * P[(P_MINV + 1) * LANES + j]
        roll = -arm * fy_sum * P[(P_MINV + 2) * LANES + j]
        KIN[KIN_PITCH * LANES + j] = pitch
        KIN[KIN_ROLL * LANES + j] = roll
        KIN[KIN_YAW * LANES + j] = yaw / P[P_YAW_I * LANES + j]
        if active:  # the strut's relative acceleration B[i, θ]·θ̈ + B[i, φ]·φ̈ in the derivative term
            for i in range(3):
                KIN[(KIN_U + i) * LANES + j] += P[(P_KD + i) * LANES + j] * (
                    P[(P_B + 3 * i + 1) * LANES + j] * pitch + P[(P_B + 3 * i + 2) * LANES + j] * roll)


@njit(cache=True, error_model="numpy")
def _rolling(P, Y, KIN, DY, AUX, m, energy, with_aux):
    """The wheels' spin, the axles' fore-aft motion and the body's surge, sway, yaw, pitch and roll from the ground
    loads (SPEC §8), after :func:`_forces`.

    With the drag ``D`` and side force ``F`` of :func:`_ground_loads`: ``wheels·I·ω̇ = D·r − T`` with the
    rolling resistance's and the main gears' brake torque ``T`` (``laws.wheel_torque``); the axle's
    effective mass moves with the body's surge, ``m_x·(u̇ − ẍ) = k_x·x + c_x·ẋ + F_x`` against the
    gear's fore-aft bending ``x`` (positive aft), and the bending decelerates the body,
    ``M·u̇ = −Σ (k_x·x + c_x·ẋ)``; sideways likewise, ``m_y·(v̇ + ÿ) = F_y − k_y·y − c_y·ẏ`` against
    the lateral bending ``y`` (positive right) and ``M·v̇ = Σ (k_y·y + c_y·ẏ)``. With ``energy`` the skid's ``D·v_s``, the side slip's ``−F·v_c``, the
    bending damper's and the torque's power join the dissipated power, and ``−Σ F_x·V`` at the
    touchdown's forward speed ``V`` is the runway's work in the frame that moves at it.
    """
    for j in range(m):
        speed = P[P_FORWARD * LANES + j]
        resistance, brake = P[P_ROLL_RES * LANES + j], P[P_BRAKE * LANES + j]
        psi = Y[Q_YAW * LANES + j]
        ground = 0.0
        dissipated = 0.0
        load = 0.0
        sideways = 0.0
        # the axles' accelerations relative to the body, then the body's surge and sway that their bending gives
        for i in range(3):
            omega, x, xd = Y[(Q_OMEGA + i) * LANES + j], Y[(Q_AFT + i) * LANES + j], Y[(Q_AFT_V + i) * LANES + j]
            radius = P[(P_ROLL_R + i) * LANES + j]
            vertical = KIN[(KIN_FT + i) * LANES + j]
            drag, side = KIN[(KIN_DRAG + i) * LANES + j], KIN[(KIN_SIDE + i) * LANES + j]
            aft = drag + psi * side  # -F_x: the ground's load on the aircraft, aft along the runway
            torque, torque_power = wheel_torque(resistance, vertical, radius, brake if i > 0 else 0.0, omega)
            bending, bending_power = linear_strut_force(P[(P_AFT_K + i) * LANES + j], P[(P_AFT_C + i) * LANES + j],
                                                        x, xd)
            w, wd = Y[(Q_LAT + i) * LANES + j], Y[(Q_LAT_V + i) * LANES + j]
            lateral, lateral_power = linear_strut_force(P[(P_LAT_K + i) * LANES + j], P[(P_LAT_C + i) * LANES + j],
                                                        w, wd)
            load += bending
            sideways += lateral
            DY[(Q_OMEGA + i) * LANES + j] = (drag * radius - torque) / (P[(P_WHEELS + i) * LANES + j]
                                                                         * P[(P_WHEEL_I + i) * LANES + j])
            DY[(Q_AFT + i) * LANES + j] = xd
            DY[(Q_AFT_V + i) * LANES + j] = (aft - bending) / P[(P_AFT_M + i) * LANES + j]
            DY[(Q_LAT + i) * LANES + j] = wd
            DY[(Q_LAT_V + i) * LANES + j] = (side - psi * drag - lateral) / P[(P_LAT_M + i) * LANES + j]
            ground += aft * speed
            dissipated += (drag * KIN[(KIN_SKID + i) * LANES + j] - side * KIN[(KIN_SLIP + i) * LANES + j]
                           + bending_power + lateral_power + torque_power)
            if with_aux:
                AUX[(C_DRAG + i) * LANES + j] = aft
                AUX[(C_WHEEL + i) * LANES + j] = omega
                AUX[(C_AFT + i) * LANES + j] = x
                # the runway axes' side load, outboard: to the left for the left gear
                AUX[(C_SIDE + i) * LANES + j] = (side - psi * drag) * (-1.0 if i == 1 else 1.0)
                AUX[(C_LAT + i) * LANES + j] = w * (-1.0 if i == 1 else 1.0)
        surge = -load * P[P_MINV * LANES + j]
        sway = sideways * P[P_MINV * LANES + j]
        DY[Q_SURGE * LANES + j] = surge
        DY[Q_SWAY * LANES + j] = sway
        DY[Q_YAW * LANES + j] = Y[Q_YAW_RATE * LANES + j]
        DY[Q_YAW_RATE * LANES + j] = KIN[KIN_YAW * LANES + j]
        DY[7 * LANES + j] += KIN[KIN_PITCH * LANES + j]
        DY[8 * LANES + j] += KIN[KIN_ROLL * LANES + j]
        for i in range(3):  # the axles move with the body
            DY[(Q_AFT_V + i) * LANES + j] += surge
            DY[(Q_LAT_V + i) * LANES + j] -= sway
        if energy:
            DY[Q_DISS * LANES + j] += dissipated
            DY[Q_GROUND * LANES + j] = ground


@njit(cache=True, error_model="numpy")
def _channels(P, Y, KIN, DY, AUX, m):
    """The other channels of ``AUX``: coordinates and their rates, strut travel, rates and forces, flow."""
    for k in range(6):
        for j in range(m):
            AUX[(C_Q + k) * LANES + j] = Y[k * LANES + j]
            AUX[(C_QD + k) * LANES + j] = Y[(6 + k) * LANES + j]
            AUX[(C_QDD + k) * LANES + j] = DY[(6 + k) * LANES + j]
    for i in range(3):
        for j in range(m):
            AUX[(C_RD + i) * LANES + j] = KIN[(KIN_RD + i) * LANES + j]
            AUX[(C_RV + i) * LANES + j] = KIN[(KIN_RV + i) * LANES + j]
            AUX[(C_FT + i) * LANES + j] = KIN[(KIN_FT + i) * LANES + j]
            AUX[(C_RA + i) * LANES + j] = (_body(P, j, 3 * i, 1, DY[6 * LANES + j], DY[7 * LANES + j], DY[8 * LANES + j])
                                           - DY[(9 + i) * LANES + j])
            AUX[(C_FLOW + i) * LANES + j] = P[(P_QC + i) * LANES + j] * AUX[(C_L + i) * LANES + j]


@njit(cache=True, error_model="numpy")
def rhs(P, Y, DY, AUX, lane, work, kind, m, time, with_aux):
    """Right-hand side of the first ``m`` lanes at states ``Y``: fills ``DY`` and, with ``with_aux``, ``AUX``.

    ``lane = (LW, LATCH, STEP)``, the lanes' own state beside ``Y``: ``LW`` (3 rows)
    holds the warm-start valve displacements and receives the solution; ``LATCH``
    (3 rows) is 1 for a tyre that has met the runway (sequential touchdown of the
    paper's model); ``STEP`` is each lane's RK4 step. ``kind = (active, unilateral,
    physical, oleo, energy, rolling)`` is the group's, the same for every lane (``oleo``: the
    group has oleo struts; ``rolling``: a forward speed spins the wheels). ``DY`` gets the 12 rates of ``[q, q̇]`` and, with
    ``energy``, the power rows ``Q_*``. ``time = (t0, frac)``: the lanes are at times
    ``t0 + frac·STEP[j]`` (the physical model's lift depends on it). Returns how
    many lanes' algebraic loop failed to converge; they are marked 1 in
    ``work[WORK_FAIL]`` (which is never cleared here).
    """
    LW, LATCH, STEP = lane
    active, unilateral, physical, oleo, energy, rolling = kind
    t0, frac = time
    KIN, FAIL = work[WORK_KIN], work[WORK_FAIL]
    if physical:
        _kinematics_physical(P, Y, KIN, m, oleo, t0, frac, STEP)
    else:
        _kinematics(P, Y, LATCH, KIN, m, unilateral)
    if rolling:
        _ground_loads(P, Y, KIN, m, active)
    failed = 0
    if active:
        NEWT = work[WORK_NEWTON]
        _restart(LW, NEWT, m)
        searching = _newton_pass(P, KIN, LW, NEWT, m, True, 0.0)
        for _ in range(NEWTON_PASSES):
            if searching == 0:
                break
            searching = _newton_pass(P, KIN, LW, NEWT, m, False, 1.0)
        for j in range(m):
            st = NEWT[N_ST * LANES + j]
            if st == SEARCHING or st == BACKTRACK:
                st = CONVERGED if _newton_lane(P, KIN, LW, NEWT, j, NEWTON_MAXIT - NEWT[N_NIT * LANES + j]) else FAILED
            if st == FAILED:
                FAIL[j] = 1.0
                failed += 1
    _forces(P, KIN, LW, Y, DY, AUX, m, active, physical, energy, with_aux)
    if rolling:
        _rolling(P, Y, KIN, DY, AUX, m, energy, with_aux)
    if with_aux:
        _channels(P, Y, KIN, DY, AUX, m)
    return failed
