"""Compiled core: fixed-step RK4 over a batch of touchdowns (numba only).

A passive design in a landing without sequential contact is linear, ``ẏ = S y``:
it is stepped exactly, ``y(t + Δt) = exp(S Δt) y(t)``, with the transition matrix
that ``_pack`` puts in its parameter row (``P_EXACT``, ``P_PHI``).

Everything here works on float64 arrays laid out by ``_pack``; no config objects,
no I/O, no raising. Failures are written as status codes (``errors.STATUS_*``).

Per batch row the state is ``y = [q (6), q̇ (6)]``. The actuator's derivative term
makes the valve displacement ``l`` depend on the relative acceleration, which
depends on the actuator force: at every right-hand-side evaluation the three
valve displacements are found by Newton's method on

    R(l) = l - sat_l(kp*rv + ki*rd + kd*(a0 - A f(l))) = 0,

where ``a0`` is the relative strut acceleration without actuator force and
``A = B M⁻¹ Bᵀ``. Its Jacobian ``I + diag(kd) A diag(f')`` is never singular
for non-negative gains, so the root is unique; Newton is warm-started from the
previous evaluation and converges in one to three iterations.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

# Parameter columns (owned by _pack; repeated here as literals for the compiler).
P_MINV = 0
P_G = 6
P_KS = 15
P_CS = 18
P_KT = 21
P_C1 = 24
P_C2 = 27
P_KP = 30
P_KI = 33
P_KD = 36
P_A = 39
P_LMAX = 48
P_FMAX = 51
P_GAP = 54
P_UNILATERAL = 57
P_ACTIVE = 58
P_QC = 59
P_KAPPA = 62
P_EXACT = 63
P_PHI = 64  # 144 values: the transition matrix over one sample, row-major
N_PARAM = 208

# Channel rows of the metrics and recordings (defined with the channel names).
from activegear.signals.layout import (  # noqa: E402
    C_F,
    C_FLOW,
    C_FS,
    C_FT,
    C_L,
    C_Q,
    C_QD,
    C_QDD,
    C_RA,
    C_RD,
    C_RV,
    N_CH,
    N_CH_ACTIVE,
    N_CH_PASSIVE,
)

BOUND_DISP = 10.0   # m
BOUND_ANGLE = 1.0   # rad
NEWTON_MAXIT = 40
#: Samples between two checks of the partial cost against a row's bound.
CHECK_EVERY = 50

from activegear.errors import (  # noqa: E402
    STATUS_BOUND,
    STATUS_LOOP,
    STATUS_NONFINITE,
    STATUS_OK,
    STATUS_STOPPED,
)


@njit(cache=True, inline="always", error_model="numpy")
def _sat(x, limit):
    if x > limit:
        return limit
    if x < -limit:
        return -limit
    return x


@njit(cache=True, inline="always", error_model="numpy")
def _force(p, i, l):
    """Actuator force of gear ``i`` at valve displacement ``l`` and its slope (0 when limited)."""
    g = p[P_C1 + i] * l + p[P_C2 + i] * l * abs(l)
    s = p[P_C1 + i] + 2.0 * p[P_C2 + i] * abs(l)
    if abs(g) >= p[P_FMAX + i]:
        return _sat(g, p[P_FMAX + i]), 0.0
    return g, s


@njit(cache=True, inline="always", error_model="numpy")
def _loop(l0, l1, l2, u0, u1, u2, p):
    """Residual ``R(l) = l - sat(u - kd A f(l))`` of the algebraic loop and its Jacobian."""
    g0, s0 = _force(p, 0, l0)
    g1, s1 = _force(p, 1, l1)
    g2, s2 = _force(p, 2, l2)
    kd0, kd1, kd2 = p[P_KD + 0], p[P_KD + 1], p[P_KD + 2]
    v0 = u0 - kd0 * (p[P_A + 0] * g0 + p[P_A + 1] * g1 + p[P_A + 2] * g2)
    v1 = u1 - kd1 * (p[P_A + 3] * g0 + p[P_A + 4] * g1 + p[P_A + 5] * g2)
    v2 = u2 - kd2 * (p[P_A + 6] * g0 + p[P_A + 7] * g1 + p[P_A + 8] * g2)
    # rows whose command is limited do not depend on l
    smooth = s0 > 0.0 and s1 > 0.0 and s2 > 0.0
    if abs(v0) > p[P_LMAX + 0]:
        v0 = _sat(v0, p[P_LMAX + 0])
        kd0 = 0.0
        smooth = False
    if abs(v1) > p[P_LMAX + 1]:
        v1 = _sat(v1, p[P_LMAX + 1])
        kd1 = 0.0
        smooth = False
    if abs(v2) > p[P_LMAX + 2]:
        v2 = _sat(v2, p[P_LMAX + 2])
        kd2 = 0.0
        smooth = False
    return (l0 - v0, l1 - v1, l2 - v2,
            1.0 + kd0 * p[P_A + 0] * s0, kd0 * p[P_A + 1] * s1, kd0 * p[P_A + 2] * s2,
            kd1 * p[P_A + 3] * s0, 1.0 + kd1 * p[P_A + 4] * s1, kd1 * p[P_A + 5] * s2,
            kd2 * p[P_A + 6] * s0, kd2 * p[P_A + 7] * s1, 1.0 + kd2 * p[P_A + 8] * s2, smooth)


@njit(cache=True, inline="always", error_model="numpy")
def _rhs(y, p, lw, latch, dy, aux):
    """Right-hand side at state ``y``; fills ``dy`` (12) and ``aux`` (N_CH, optional channels).

    ``lw`` (3) holds the warm-start valve displacements and receives the solution.
    ``latch`` (3) is 1 for a tyre that has met the runway (sequential touchdown):
    before that a tyre only pushes, afterwards it is linear like the others.
    Returns False when the algebraic loop fails to converge.
    """
    z, th, ph = y[0], y[1], y[2]
    zd, thd, phd = y[6], y[7], y[8]
    # strut kinematics rd = G q_body - q_gear
    rd0 = p[P_G + 0] * z + p[P_G + 1] * th + p[P_G + 2] * ph - y[3]
    rd1 = p[P_G + 3] * z + p[P_G + 4] * th + p[P_G + 5] * ph - y[4]
    rd2 = p[P_G + 6] * z + p[P_G + 7] * th + p[P_G + 8] * ph - y[5]
    rv0 = p[P_G + 0] * zd + p[P_G + 1] * thd + p[P_G + 2] * phd - y[9]
    rv1 = p[P_G + 3] * zd + p[P_G + 4] * thd + p[P_G + 5] * phd - y[10]
    rv2 = p[P_G + 6] * zd + p[P_G + 7] * thd + p[P_G + 8] * phd - y[11]
    fp0 = p[P_KS + 0] * rd0 + p[P_CS + 0] * rv0
    fp1 = p[P_KS + 1] * rd1 + p[P_CS + 1] * rv1
    fp2 = p[P_KS + 2] * rd2 + p[P_CS + 2] * rv2
    c0 = y[3] - p[P_GAP + 0]
    c1 = y[4] - p[P_GAP + 1]
    c2 = y[5] - p[P_GAP + 2]
    if p[P_UNILATERAL] > 0.0:
        if latch[0] == 0.0:
            c0 = max(c0, 0.0)
        if latch[1] == 0.0:
            c1 = max(c1, 0.0)
        if latch[2] == 0.0:
            c2 = max(c2, 0.0)
    ft0 = p[P_KT + 0] * c0
    ft1 = p[P_KT + 1] * c1
    ft2 = p[P_KT + 2] * c2
    f0 = 0.0
    f1 = 0.0
    f2 = 0.0
    l0 = 0.0
    l1 = 0.0
    l2 = 0.0
    ok = True
    if p[P_ACTIVE] > 0.0:
        # a0: relative acceleration with the passive forces only, a0 = -A fp + ft / m
        a00 = -(p[P_A + 0] * fp0 + p[P_A + 1] * fp1 + p[P_A + 2] * fp2) + ft0 * p[P_MINV + 3]
        a01 = -(p[P_A + 3] * fp0 + p[P_A + 4] * fp1 + p[P_A + 5] * fp2) + ft1 * p[P_MINV + 4]
        a02 = -(p[P_A + 6] * fp0 + p[P_A + 7] * fp1 + p[P_A + 8] * fp2) + ft2 * p[P_MINV + 5]
        kd0, kd1, kd2 = p[P_KD + 0], p[P_KD + 1], p[P_KD + 2]
        u0 = p[P_KP + 0] * rv0 + p[P_KI + 0] * rd0 + kd0 * a00
        u1 = p[P_KP + 1] * rv1 + p[P_KI + 1] * rd1 + kd1 * a01
        u2 = p[P_KP + 2] * rv2 + p[P_KI + 2] * rd2 + kd2 * a02
        l0, l1, l2 = lw[0], lw[1], lw[2]
        ok = False
        r0, r1, r2, j00, j01, j02, j10, j11, j12, j20, j21, j22, smooth = _loop(l0, l1, l2, u0, u1, u2, p)
        for _ in range(NEWTON_MAXIT):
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
            # Newton's error after this step is below kappa*dmax² (kappa = max c2/c1),
            # so a small enough step is final without another residual evaluation
            if dmax <= tol or (smooth and p[P_KAPPA] * dmax * dmax <= tol):
                l0 -= d0
                l1 -= d1
                l2 -= d2
                ok = True
                break
            # backtrack while the residual does not decrease (limits make it piecewise smooth)
            norm = r0 * r0 + r1 * r1 + r2 * r2
            alpha = 1.0
            while True:
                t0 = l0 - alpha * d0
                t1 = l1 - alpha * d1
                t2 = l2 - alpha * d2
                r0, r1, r2, j00, j01, j02, j10, j11, j12, j20, j21, j22, smooth = _loop(t0, t1, t2, u0, u1, u2, p)
                if r0 * r0 + r1 * r1 + r2 * r2 < norm or alpha < 1e-6:
                    break
                alpha *= 0.5
            l0, l1, l2 = t0, t1, t2
            if not (math.isfinite(l0) and math.isfinite(l1) and math.isfinite(l2)):
                break
        lw[0], lw[1], lw[2] = l0, l1, l2
        f0 = _force(p, 0, l0)[0]
        f1 = _force(p, 1, l1)[0]
        f2 = _force(p, 2, l2)[0]
    fs0 = fp0 + f0
    fs1 = fp1 + f1
    fs2 = fp2 + f2
    # equations of motion: diag(M) q̈ = -Bᵀ Fs - [0, 0, 0, Ft]
    dy[0] = zd
    dy[1] = thd
    dy[2] = phd
    dy[3] = y[9]
    dy[4] = y[10]
    dy[5] = y[11]
    dy[6] = -(p[P_G + 0] * fs0 + p[P_G + 3] * fs1 + p[P_G + 6] * fs2) * p[P_MINV + 0]
    dy[7] = -(p[P_G + 1] * fs0 + p[P_G + 4] * fs1 + p[P_G + 7] * fs2) * p[P_MINV + 1]
    dy[8] = -(p[P_G + 2] * fs0 + p[P_G + 5] * fs1 + p[P_G + 8] * fs2) * p[P_MINV + 2]
    dy[9] = (fs0 - ft0) * p[P_MINV + 3]
    dy[10] = (fs1 - ft1) * p[P_MINV + 4]
    dy[11] = (fs2 - ft2) * p[P_MINV + 5]
    if aux.shape[0] > 0:
        for k in range(6):
            aux[C_Q + k] = y[k]
            aux[C_QD + k] = y[6 + k]
            aux[C_QDD + k] = dy[6 + k]
        aux[C_RD + 0] = rd0
        aux[C_RD + 1] = rd1
        aux[C_RD + 2] = rd2
        aux[C_RV + 0] = rv0
        aux[C_RV + 1] = rv1
        aux[C_RV + 2] = rv2
        aux[C_FS + 0] = fs0
        aux[C_FS + 1] = fs1
        aux[C_FS + 2] = fs2
        aux[C_FT + 0] = ft0
        aux[C_FT + 1] = ft1
        aux[C_FT + 2] = ft2
        aux[C_F + 0] = f0
        aux[C_F + 1] = f1
        aux[C_F + 2] = f2
        aux[C_L + 0] = l0
        aux[C_L + 1] = l1
        aux[C_L + 2] = l2
        aux[C_FLOW + 0] = p[P_QC + 0] * l0
        aux[C_FLOW + 1] = p[P_QC + 1] * l1
        aux[C_FLOW + 2] = p[P_QC + 2] * l2
        for i in range(3):
            aux[C_RA + i] = (p[P_G + 3 * i] * dy[6] + p[P_G + 3 * i + 1] * dy[7] + p[P_G + 3 * i + 2] * dy[8]) - dy[9 + i]
    return ok


@njit(cache=True, error_model="numpy")
def _accumulate(aux, n_ch, t, w, sumsq, peak, itae):
    """Add one sample of the first ``n_ch`` channels; returns False if any is not finite."""
    wt = w * t
    total = 0.0
    for c in range(n_ch):
        x = aux[c]
        ax = abs(x)
        sq = x * x
        total += sq
        sumsq[c] += sq
        peak[c] = max(peak[c], ax)
        itae[c] += wt * ax
    return math.isfinite(total)


@njit(cache=True, error_model="numpy")
def _partial_cost(w, n_ch, n_samples, sumsq, peak, itae):
    """Weighted sum of the measures accumulated so far (a lower bound of the final one for w >= 0)."""
    total = 0.0
    for c in range(n_ch):
        total += w[0, c] * itae[c] + w[1, c] * peak[c]
        if w[2, c] != 0.0:
            total += w[2, c] * math.sqrt(sumsq[c] / (n_samples + 1))
    return total


@njit(cache=True, inline="always", error_model="numpy")
def _linear_step(y, p, yt):
    """``y <- Φ y`` with ``Φ`` at ``p[P_PHI:]`` (row-major); sums in pairs for a shorter dependency chain."""
    y0, y1, y2, y3, y4, y5 = y[0], y[1], y[2], y[3], y[4], y[5]
    y6, y7, y8, y9, y10, y11 = y[6], y[7], y[8], y[9], y[10], y[11]
    for r in range(12):
        b = P_PHI + 12 * r
        yt[r] = (((p[b] * y0 + p[b + 1] * y1 + p[b + 2] * y2) + (p[b + 3] * y3 + p[b + 4] * y4 + p[b + 5] * y5))
                 + ((p[b + 6] * y6 + p[b + 7] * y7 + p[b + 8] * y8) + (p[b + 9] * y9 + p[b + 10] * y10 + p[b + 11] * y11)))
    for r in range(12):
        y[r] = yt[r]


@njit(cache=True, error_model="numpy")
def _check(y):
    for k in range(12):
        if not math.isfinite(y[k]):
            return STATUS_NONFINITE
    if abs(y[0]) > BOUND_DISP or abs(y[3]) > BOUND_DISP or abs(y[4]) > BOUND_DISP or abs(y[5]) > BOUND_DISP:
        return STATUS_BOUND
    if abs(y[1]) > BOUND_ANGLE or abs(y[2]) > BOUND_ANGLE:
        return STATUS_BOUND
    return STATUS_OK


@njit(cache=True, error_model="numpy")
def _run_one(p, y0, nsub, n_samples, dt_sample, record_every, cost_w, bound, sumsq, peak, itae, rec):
    """Integrate one touchdown; returns (status, index of the last good sample).

    Every ``CHECK_EVERY`` samples, a row with a finite ``bound`` stops (``STATUS_STOPPED``)
    once ``_partial_cost(cost_w, ...)`` exceeds it.
    """
    y = y0.copy()
    yt = np.empty(12)
    k1 = np.empty(12)
    k2 = np.empty(12)
    k3 = np.empty(12)
    k4 = np.empty(12)
    aux = np.empty(N_CH)
    noaux = np.empty(0)
    lw = np.zeros(3)
    latch = np.zeros(3)
    h = dt_sample / nsub
    n_ch = N_CH_ACTIVE if p[P_ACTIVE] > 0.0 else N_CH_PASSIVE
    exact = p[P_EXACT] > 0.0
    unilateral = p[P_UNILATERAL] > 0.0
    steps = 0 if exact else nsub  # RK4 steps per sample
    for c in range(N_CH):
        sumsq[c] = 0.0
        peak[c] = 0.0
        itae[c] = 0.0
    for s in range(n_samples + 1):
        t = s * dt_sample
        # first RK stage of this sample doubles as the channel evaluation
        if not _rhs(y, p, lw, latch, k1, aux):
            return STATUS_LOOP, s
        w = dt_sample if 0 < s < n_samples else 0.5 * dt_sample
        if not _accumulate(aux, n_ch, t, w, sumsq, peak, itae):
            return STATUS_NONFINITE, s
        if record_every > 0 and s % record_every == 0:
            j = s // record_every
            for c in range(N_CH):
                rec[c, j] = aux[c]
        if s == n_samples:
            break
        if (s % CHECK_EVERY == 0 and bound < math.inf and s > 0
                and _partial_cost(cost_w, n_ch, n_samples, sumsq, peak, itae) > bound):
            return STATUS_STOPPED, s
        if exact:
            _linear_step(y, p, yt)
        for sub in range(steps):
            if sub > 0:
                if not _rhs(y, p, lw, latch, k1, noaux):
                    return STATUS_LOOP, s
            for k in range(12):
                yt[k] = y[k] + 0.5 * h * k1[k]
            if not _rhs(yt, p, lw, latch, k2, noaux):
                return STATUS_LOOP, s
            for k in range(12):
                yt[k] = y[k] + 0.5 * h * k2[k]
            if not _rhs(yt, p, lw, latch, k3, noaux):
                return STATUS_LOOP, s
            for k in range(12):
                yt[k] = y[k] + h * k3[k]
            if not _rhs(yt, p, lw, latch, k4, noaux):
                return STATUS_LOOP, s
            for k in range(12):
                y[k] += h / 6.0 * (k1[k] + 2.0 * (k2[k] + k3[k]) + k4[k])
            if unilateral:
                for i in range(3):
                    if y[3 + i] >= p[P_GAP + i]:
                        latch[i] = 1.0
        st = _check(y)
        if st != STATUS_OK:
            return st, s
    return STATUS_OK, n_samples


@njit(cache=True, parallel=True, error_model="numpy")
def simulate_batch(order, params, y0, nsub, n_samples, dt_sample, record_every, cost_w, bound,
                   sumsq, peak, itae, status, last, rec):
    """Integrate every row of ``params``/``y0`` (rows with ``nsub <= 0`` are skipped).

    The threads split ``order`` (a permutation of the rows) into contiguous chunks,
    so the caller can deal costly and cheap rows out evenly without moving data.

    ``cost_w`` (n_batch, 3, N_CH) weighs the ITAE, peak and RMS of every channel and
    ``bound`` (n_batch,) is the cost above which a row may stop early (``inf``: never).

    Outputs (preallocated): ``sumsq``, ``peak``, ``itae`` (n_batch, N_CH) over the
    sample grid ``t_s = s*dt_sample, s = 0..n_samples``; ``status`` and ``last``
    (n_batch,); ``rec`` (n_batch, N_CH, n_rec) every ``record_every`` samples.
    """
    for k in prange(order.shape[0]):
        i = order[k]
        if nsub[i] <= 0:
            continue
        st, s = _run_one(params[i], y0[i], nsub[i], n_samples, dt_sample, record_every, cost_w[i], bound[i],
                         sumsq[i], peak[i], itae[i], rec[i])
        status[i] = st
        last[i] = s
