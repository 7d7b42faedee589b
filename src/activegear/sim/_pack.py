"""Turn a :class:`~activegear.model.TouchdownModel` into the kernel's float64 arrays.

This module alone fills the kernel's parameter columns (``P_*``, defined in
``_columns``) and chooses each design's RK4 step from the model's linearisation.
The parameters that go in as they are (the parameter table's ``column``s) are
copied in one loop; the quantities the model derives from them one by one.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.linalg

from typing import NamedTuple

from activegear.config.parameters import kernel_columns
from activegear.errors import Status
from activegear.model import TouchdownModel
from activegear.model.laws import BRAKE_SPEED, FRICTION_CAP
from activegear.model.linear import eigenvalues
from activegear.model.oleo import static_strut_loads
from activegear.signals.comfort import wk_discrete
from activegear.sim import _columns as col

#: Largest |z| or |z_i| [m] before a landing counts as diverged: the paper's model, which
#: has nowhere to go, and the physical one, whose aircraft may bounce off and fly on.
BOUND_DISPLACEMENT = {False: 10.0, True: 1000.0}
#: Largest |eigenvalue| * step of the linearised system (RK4 is stable to 2.8).
STEP_FACTOR = 2.0
#: Largest |eigenvalue| * step with the end stops engaged, for a design with oleo struts, whose bottom stop
#: is metal to metal: at 0.5 a bottoming strut's acceleration matches the reference within 0.03 %.
STOP_STEP_FACTOR = 0.5
#: Accumulated RK4 error allowed per mode (see :func:`step_limit`). At 1e-2 the
#: measures of random designs stay within 2e-4 of the solve_ivp reference
#: (tests/sim/test_reference.py), a light airframe on a stiff tyre within 7e-4,
#: and the A320's preset designs keep one step per 1 ms sample.
STEP_ACCURACY = 1e-2


class Packed(NamedTuple):
    """The kernel's inputs for a batch of ``n`` designs.

    Attributes
    ----------
    params : ndarray, shape (n, N_PARAM)
        Each design's parameter row (the columns of ``_columns``).
    y0 : ndarray, shape (n, 12)
        Initial states.
    nsub : ndarray of int64, shape (n,)
        RK4 steps per sample interval (1 for a row stepped exactly); 0 for a row that is not run.
    status : ndarray of int64, shape (n,)
        :class:`~activegear.errors.Status` of each row before the run: ``OK`` for the rows
        that run, ``STIFF`` where more than ``max_substeps`` would be needed and
        ``ILL_CONDITIONED`` where the linearised system cannot be inverted.
    """

    params: np.ndarray
    y0: np.ndarray
    nsub: np.ndarray
    status: np.ndarray


def pack(model: TouchdownModel, *, sample_dt: float, max_substeps: int) -> Packed:
    """Kernel inputs for a batch (see :class:`Packed`)."""
    with np.errstate(all="ignore"):  # absurd values overflow here; the kernel flags their landings
        return _pack(model, sample_dt, max_substeps)


def _pack(model: TouchdownModel, sample_dt: float, max_substeps: int):
    n = len(model)
    P = np.zeros((n, col.N_PARAM))
    P[:, col.P_MINV:col.P_MINV + 6] = 1.0 / model.mass
    P[:, col.P_B:col.P_B + 9] = model.B[:, :3].ravel()
    for p in kernel_columns():  # every parameter of the table that is packed as it is
        at = col.kernel_column(p.column)
        P[:, at:at + p.width] = model.columns[p.column]
    P[:, col.P_C1:col.P_C1 + 3] = model.c1
    P[:, col.P_C2:col.P_C2 + 3] = model.c2
    P[:, col.P_LOOP:col.P_LOOP + 9] = model.loop.ravel()
    P[:, col.P_LMAX:col.P_LMAX + 3] = model.valve_limit
    P[:, col.P_RUNWAY:col.P_RUNWAY + 3] = model.runway
    P[:, col.P_UNILATERAL] = 1.0 if model.sequential else 0.0
    P[:, col.P_ACTIVE] = model.acting
    P[:, col.P_QC:col.P_QC + 3] = model.qc
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.where(model.active, np.where(model.c2 > 0, model.c2 / model.c1, 0.0), 0.0)
    P[:, col.P_KAPPA] = np.nan_to_num(kappa, nan=np.inf).max(axis=1)
    _physical_columns(P, model, sample_dt)
    exact = _exact_rows(P, model, sample_dt)
    # a row stepped exactly needs no substeps at any stiffness (h = inf)
    h = np.minimum(step_limit(model, rows=~exact), wheel_step_limit(model))
    with np.errstate(divide="ignore", invalid="ignore"):
        need = np.ceil(sample_dt / h)
    nsub = np.where(np.isfinite(need), np.maximum(need, 1), np.inf)
    status = np.where(nsub > max_substeps, Status.STIFF, Status.OK)
    status = np.where(~exact & model.ill_conditioned(_linearisation_valve(model)), Status.ILL_CONDITIONED, status)
    nsub = np.where(status == Status.OK, nsub, 0)
    return Packed(P, model.y0, nsub.astype(np.int64), status.astype(np.int64))


@lru_cache(maxsize=8)
def _comfort_filter(sample_dt: float) -> np.ndarray:
    """The W_k filter's discrete ``A, B, C, D`` over one sample, as one parameter block."""
    A, B, C, D = wk_discrete(sample_dt)
    return np.concatenate([A.ravel(), B, C, [D]])


def _physical_columns(P, model: TouchdownModel, sample_dt: float) -> None:
    """The columns of the physical model and of the engineering measures (see ``_columns``)."""
    oleo = model.oleo
    P[:, col.P_PHYSICAL] = 1.0 if model.physical else 0.0
    P[:, col.P_OLEO_ANY] = oleo.any(axis=1)
    P[:, col.P_ROLLING] = 1.0 if model.rolling else 0.0
    P[:, col.P_ARM] = model.aircraft.cg_height if model.rolling else 0.0
    P[:, col.P_GRAVITY] = model.gravity
    P[:, col.P_LIFT] = model.lift_weight / model.mass[0]
    P[:, col.P_KSTOP:col.P_KSTOP + 3] = np.where(np.isfinite(model.stroke) | oleo, model.stop_stiffness, 0.0)
    # a linear strut's gas parameters are the table's fill values (no area, a unit volume): its gas terms vanish
    P[:, col.P_OLEO:col.P_OLEO + 3] = oleo
    with np.errstate(divide="ignore", invalid="ignore"):
        P[:, col.P_TOPOUT:col.P_TOPOUT + 3] = np.where(oleo, model.top_out_preload / model.top_out_stiffness, 0.0)
    P[:, col.P_TOPOUT_K:col.P_TOPOUT_K + 3] = model.top_out_stiffness
    P[:, col.P_TOPOUT_C:col.P_TOPOUT_C + 3] = model.top_out_damping
    for at, k in ((col.P_PIN_X, 0), (col.P_PIN_A, 1), (col.P_PIN_D, 2)):
        P[:, at:at + 3 * col.N_PIN] = model.pin[:, :, k].reshape(len(model), -1)
    P[:, col.P_PIN_K:col.P_PIN_K + 3] = model.pin_coefficient
    P[:, col.P_ORIFICE:col.P_ORIFICE + 3] = model.orifice
    P[:, col.P_REBOUND:col.P_REBOUND + 3] = model.rebound_orifice
    P[:, col.P_DP:col.P_DP + 3] = model.pressure_drop
    P[:, col.P_MASS:col.P_MASS + 6] = model.mass
    P[:, col.P_ENERGY0] = model.energy0
    P[:, col.P_BOUND] = BOUND_DISPLACEMENT[model.physical]
    P[:, col.P_WK_A:col.P_WK_D + 1] = _comfort_filter(float(sample_dt))


def _exact_rows(P, model: TouchdownModel, sample_dt: float) -> np.ndarray:
    """Mark the linear rows (passive, simultaneous contact) and store ``exp(A Δt)`` in them; returns the mask."""
    exact = (P[:, col.P_ACTIVE] == 0.0) & (P[:, col.P_UNILATERAL] == 0.0) & (P[:, col.P_PHYSICAL] == 0.0)
    if not exact.any():
        return exact
    struts = np.hstack([model.ks, model.cs])
    unique, inverse = np.unique(struts[exact], axis=0, return_inverse=True)  # often one passive design
    A = model.state_matrices(np.zeros((len(unique), 3)), unique[:, 3:], unique[:, :3])
    ok = np.isfinite(A).all(axis=(1, 2))  # each strut set on its own: a bad one leaves the others exact
    phi = np.zeros((len(unique), col.N_PHI))
    with np.errstate(all="ignore"):
        for i in np.flatnonzero(ok):
            try:
                phi[i] = scipy.linalg.expm(A[i] * sample_dt).ravel()
            except (ValueError, np.linalg.LinAlgError, OverflowError):
                ok[i] = False
    ok &= np.isfinite(phi).all(axis=1)
    phi[~ok] = 0.0
    rows = inverse.ravel()
    P[exact, col.P_PHI:col.P_PHI + col.N_PHI] = phi[rows]
    exact[exact] = ok[rows]  # the others are left to RK4, which flags what is wrong
    P[exact, col.P_EXACT] = 1.0
    return exact


def step_limit(model: TouchdownModel, rows: np.ndarray | None = None) -> np.ndarray:
    """Largest RK4 step [s] of each row, from the eigenvalues of its linearised system, shape (n,).

    Only the ``rows`` (a mask, all by default) are computed; the others get ``inf``.

    Two limits, the smaller wins: stability and damping of the fastest mode
    (``|λ|·h <= STEP_FACTOR``), and accuracy of every mode over its lifetime — RK4's
    relative error per step is about ``(|λ|h)⁵/120``; accumulated while the mode
    decays, its largest absolute effect is that over ``min(T, 1/(e·|Re λ|))/h``
    steps, which must stay below ``STEP_ACCURACY``. A lightly damped fast mode therefore gets more substeps than
    a heavily damped one of the same frequency. The quadratic actuator term is
    linearised at the valve displacement that the proportional term commands at the
    sink speed, a conservative slope. In the physical model the step must also be
    stable (not accurate: they last briefly) with the end stops engaged and the gas
    spring at the end of its stroke; with oleo struts, whose bottom stop is metal to metal, its ringing resolved
    (``STOP_STEP_FACTOR``) with the orifices' damping left out, as it is when the strut strikes the stop nearly at rest.
    The orifices' own fast, heavily damped mode (``2·c·ṡ`` at the sink speed over an unsprung mass) needs stability only.
    """
    valve = _linearisation_valve(model)
    duration = model.scenario.duration
    rows = np.ones(len(model), dtype=bool) if rows is None else rows
    h = np.where(rows, 0.0, np.inf)
    with np.errstate(all="ignore"):
        A = model.system_matrices(valve)
        ok = np.isfinite(A).all(axis=(1, 2)) & rows
        if model.physical:  # the end stops and a full stroke, briefly: they need a stable step only
            A_stiff = model.system_matrices(valve, stiffest=True)
            ok &= np.isfinite(A_stiff).all(axis=(1, 2))
        if ok.any():
            lam = eigenvalues(A[ok])
            mag = np.abs(lam)
            life = np.minimum(duration, 1.0 / (np.e * np.maximum(np.abs(lam.real), 1e-300)))
            h_acc = (120.0 * STEP_ACCURACY / (np.maximum(mag, 1e-300) ** 5 * life)) ** 0.25
            h_stab = STEP_FACTOR / np.maximum(mag, 1e-300)
            h[ok] = np.minimum(h_acc, h_stab).min(axis=1)
            if model.physical:
                h[ok] = np.minimum(h[ok], STEP_FACTOR / np.maximum(np.abs(eigenvalues(A_stiff[ok])), 1e-300).max(axis=1))
                # an oleo strut's metal-to-metal stop rings while struck, when the orifice hardly damps
                # it (the strut has almost stopped closing): resolve that ringing, not only survive it
                oleo = ok & model.oleo.any(axis=1)
                if oleo.any():
                    A_struck = model.system_matrices(valve, stiffest=True, oleo_damping=False)[oleo]
                    ring = np.maximum(np.abs(eigenvalues(A_struck)), 1e-300).max(axis=1)
                    h[oleo] = np.minimum(h[oleo], STOP_STEP_FACTOR / ring)
    return np.where(np.isnan(h), 0.0, h)  # eigenvalues that failed: no step is safe


def wheel_step_limit(model: TouchdownModel) -> np.ndarray:
    """Largest RK4 step [s] of the rolling wheels (SPEC §8), shape (n,); ``inf`` without a forward speed.

    As a wheel reaches the rolling speed its skid velocity goes through zero, where the
    friction law is steepest: ``dD/dv_s = μ·V/v_μ``. Through the wheel (``r²/(wheels·I)``) and the
    axle's fore-aft mass (``1/m_x``) that slope is a rate ``μ·V/v_μ·(r²/(wheels·I) + 1/m_x)`` [1/s],
    to which the bending mode adds ``c_x/m_x + sqrt(k_x/m_x)`` and a brake ``T/(ω_b·wheels·I)``; the step keeps ``STEP_FACTOR``
    over its sum. The lateral mode, decoupled from it, has its own: the cornering law's steepest slope
    ``C·V/u`` at the forward speed ``u`` through ``1/m_y``, plus ``c_y/m_y + sqrt(k_y/m_y)``; the larger counts. The vertical load ``V`` is bounded by the gear's static load plus what the tyre
    alone would take arresting the gear's static share of the mass at the sink speed,
    ``v·sqrt(k_t·m)``: more than the gear sees, since the strut is softer than the tyre.
    """
    n = len(model)
    if not model.rolling:
        return np.full(n, np.inf)
    loads = np.array(static_strut_loads(model.aircraft, model.scenario.mass_factor)) + model.mass[3:] * model.gravity
    bound = loads + model.scenario.sink_speed * np.sqrt(model.tyre_stiffness * loads / model.gravity)
    slope = min(model.tyre_friction, FRICTION_CAP) / model.skid_velocity * bound
    rotary = model.wheels * model.wheel_inertia
    brake = np.array([0.0, 1.0, 1.0]) * model.brake_torque / BRAKE_SPEED  # the brakes' steepest, as a wheel stops
    rate = (slope * (model.rolling_radius ** 2 / rotary + 1.0 / model.fore_aft_mass) + brake / rotary
            + model.fore_aft_damping / model.fore_aft_mass + np.sqrt(model.fore_aft_stiffness / model.fore_aft_mass))
    # sideways, a mode of its own: the cornering law's steepest C·V/u through the lateral mass, and the bending's
    cornering = model.cornering_stiffness * bound / model.scenario.forward_speed
    lateral = (cornering / model.lateral_mass + model.lateral_damping / model.lateral_mass
               + np.sqrt(model.lateral_stiffness / model.lateral_mass))
    return np.full(n, STEP_FACTOR / np.maximum(rate, lateral).max())


def _linearisation_valve(model: TouchdownModel) -> np.ndarray:
    """The valve displacement the proportional term commands at the sink speed: where the actuator is linearised."""
    return np.abs(model.kp * model.scenario.sink_speed)
