"""The force laws of the touchdown model, each written once (SPEC §1, §2, §7).

Two kinds live here:

- **Scalar compiled laws** (``@njit``): tyre, linear strut, gas spring and its
  energy, orifice, seal friction, end stops, actuator and lift. The kernel
  (``sim/_rhs.py``, ``sim/_engineering.py``) inlines them into its loops over
  lanes; plain Python calls them with floats (``gas_force(0.1, ...)``) and numpy
  code with arrays through :func:`on_arrays`. They take and return floats only,
  with no branch a SIMD loop cannot turn into a select.
- **Coefficients** (numpy, arrays broadcast): what the model derives from the
  parameters once per batch — the actuator's ``qc, c1, c2``, the orifice
  coefficient, the gas spring's stiffness and its inverse for the static stroke —
  and the textbook stroke estimate used in sizing.

The independent reference (``sim/reference.py``) writes every law a second time
from SPEC, on purpose, and imports nothing from here.

Conventions: stroke ``s`` (strut travel ``rd``) positive in compression, 0 at full
extension; rates in m/s; forces in N, positive in compression; SI throughout.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numba import njit

from activegear.constants import GRAVITY

_JIT = dict(cache=True, inline="always", error_model="numpy")


# ----------------------------------------------------------------------------- scalar compiled laws
@njit(**_JIT)
def clip(x, limit):
    """``x`` held within ``±limit`` (NaN stays NaN); a select, so that a loop over lanes stays SIMD."""
    return limit if x > limit else (-limit if x < -limit else x)


@njit(**_JIT)
def linear_tyre_force(kt, delta):
    """The paper's bilateral linear tyre (SPEC §1): ``kt·δ`` [N] at compression ``δ`` [m]."""
    return kt * delta


@njit(**_JIT)
def tyre_force(kt, ct, delta, rate):
    """Unilateral tyre (SPEC §7): its force [N] and the power its damping dissipates [W].

    ``Ft = max(0, kt·δ + ct·δ̇)`` while the tyre touches (``δ >= 0``), else 0: a
    tyre pushes, never pulls. While the damper holds the force at zero the elastic
    energy it releases is dissipated, so the power is ``(Ft − kt·δ⁺)·δ̇``.

    Parameters
    ----------
    kt, ct : float
        Stiffness [N/m] and damping [N·s/m].
    delta, rate : float
        Compression ``δ = z_i − runway_i`` [m] and its rate [m/s].
    """
    force = max(kt * delta + ct * rate, 0.0) if delta >= 0.0 else 0.0
    return force, (force - kt * max(delta, 0.0)) * rate


@njit(**_JIT)
def damper_power(cs, rate):
    """Power ``cs·ṡ²`` [W] a linear damper of ``cs`` [N·s/m] dissipates at rate ``ṡ`` [m/s]."""
    return cs * rate * rate


@njit(**_JIT)
def linear_strut_force(ks, cs, s, rate):
    """Spring and damper ``ks·s + cs·ṡ`` [N] (SPEC §1) and the power the damper dissipates [W]."""
    return ks * s + cs * rate, damper_power(cs, rate)


@njit(**_JIT)
def spring_energy(k, x):
    """Energy ``½·k·x²`` [J] of a linear spring of stiffness ``k`` [N/m] at extension ``x`` [m]."""
    return 0.5 * k * x * x


@njit(**_JIT)
def gas_force(s, area, p0, v0, n, outside):
    """Polytropic gas spring ``Aa·(p0·(V0/(V0 − Aa·s))ⁿ − p_out)`` [N] at stroke ``s`` [m] (SPEC §7).

    Parameters
    ----------
    s : float
        Stroke [m].
    area, p0, v0, n : float
        Piston area [m²], absolute gas pressure [Pa] and volume [m³] at full extension, polytropic index.
    outside : float
        Pressure on the piston's other side [Pa]: the atmospheric pressure
        (``constants.ATMOSPHERIC_PRESSURE``); the kernel gives 0 where the strut has no gas.
    """
    return area * (p0 * (v0 / (v0 - area * s)) ** n - outside)


@njit(**_JIT)
def gas_energy(s, area, p0, v0, n, outside):
    """Work ``∫₀ˢ gas_force ds`` [J] stored in the gas spring at stroke ``s`` (closed form; arguments of :func:`gas_force`).

    ``∫ p0 (V0/V)ⁿ dV = p0·V0·((V/V0)^(1−n) − 1)/(n − 1)``, which tends to ``−p0·V0·ln(V/V0)`` as n → 1.
    """
    log_ratio = math.log((v0 - area * s) / v0)
    k = n - 1.0
    per_pressure = -v0 * log_ratio if k == 0.0 else v0 * math.expm1(-k * log_ratio) / k
    return p0 * per_pressure - area * outside * s


@njit(**_JIT)
def orifice_force(c, c_rebound, rate):
    """Orifice damping ``c·ṡ·|ṡ|`` [N] (``c_rebound`` when ``ṡ < 0``) and the power it dissipates [W].

    ``c`` and ``c_rebound`` [kg/m] come from :func:`orifice_coefficient`.
    """
    coef = c if rate >= 0.0 else c_rebound
    return coef * rate * abs(rate), coef * abs(rate) * rate * rate


@njit(**_JIT)
def hermite(s, x0, x1, y0, y1, d0, d1):
    """Cubic Hermite interpolant on ``[x0, x1]`` through ``y0``, ``y1`` with slopes ``d0``, ``d1``, at ``s``.

    With the slopes of :func:`pin_slopes` this is the monotone cubic (PCHIP) of a metering pin's table.
    """
    h = x1 - x0
    t = (s - x0) / h
    t2 = t * t
    t3 = t2 * t
    return ((2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * h * d0 + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * h * d1)


@njit(**_JIT)
def friction_force(mu, v_eps, normal, rate):
    """Seal friction ``μ·|N|·tanh(ṡ/v_ε)`` [N] on the normal force ``N`` (the gas force) and its power [W]."""
    force = mu * abs(normal) * math.tanh(rate / v_eps)
    return force, force * rate


@njit(**_JIT)
def bottom_stop_force(k_stop, s, stroke):
    """End stop past the stroke: ``k_stop·max(s − stroke, 0)`` [N] (SPEC §7)."""
    return k_stop * max(s - stroke, 0.0)


@njit(**_JIT)
def top_out_force(k_stop, c_stop, s, rate, deflection):
    """An oleo strut's top-out stop [N], pushing the piston in, and the power its damping dissipates [W].

    A stiff, damped, unilateral contact (the law of :func:`tyre_force`, with the
    damping ``c_stop`` at the deflection ``deflection`` and in proportion to it) whose
    deflection at ``s = 0`` is ``deflection`` = preload/``k_stop``: there it carries
    the gas preload and the hanging gear's weight, so that a strut resting on it is in
    equilibrium. It lets go at ``s = deflection`` (a fraction of a millimetre), where
    the gas alone takes the load: below the preload the strut is held, moving only
    by the stop's deflection. The strut's force is the gas force less this one.
    """
    delta = deflection - s
    # the damping grows with the deflection (Hunt and Crossley 1975), so that the force has no step at contact
    return tyre_force(k_stop, c_stop * delta / deflection, delta, -rate)


@njit(**_JIT)
def stop_energy(k_stop, k_top, s, stroke, deflection, top_out):
    """Work [J] stored in an oleo strut's end stops at stroke ``s``, from ``s = 0`` (see :func:`top_out_force`).

    The bottom stop's ``½·k_stop·(s − stroke)⁺²`` and, with ``top_out`` 1, the top-out
    contact's ``½·k_top·((deflection − s)⁺² − deflection²)``.
    """
    top = spring_energy(k_top, max(deflection - s, 0.0)) - spring_energy(k_top, deflection)
    return spring_energy(k_stop, max(s - stroke, 0.0)) + top_out * top


@njit(**_JIT)
def actuator_force(c1, c2, limit, l):
    """Actuator force ``c1·l + c2·l·|l|`` [N] at valve displacement ``l`` [m], held within ``±limit``, and its slope.

    Returns the force and ``df/dl`` [N/m] (0 where the force is held). ``c1`` [N/m] and
    ``c2`` [N/m²] come from :func:`actuator_coefficients` (SPEC §2).
    """
    f = c1 * l + c2 * l * abs(l)
    slope = 0.0 if abs(f) >= limit else c1 + 2.0 * c2 * abs(l)
    return clip(f, limit), slope


#: The largest tyre-runway friction coefficient a landing case needs (14 CFR / CS 25.473(e)).
FRICTION_CAP = 0.8


@njit(**_JIT)
def tyre_drag(mu_max, skid_scale, vertical, skid):
    """Tyre drag ``D = μ·V`` [N], positive aft, and the power the skid dissipates ``D·v_s`` [W] (SPEC §8).

    ``μ = min(μ_max, 0.8)·tanh(v_s/v_μ)`` of the skid velocity ``v_s = V_x − ω·r`` [m/s] (the
    contact patch's speed over the runway, positive while the wheel turns slower than it rolls):
    the friction grows with the skid, in proportion at first (a slip stiffness ``μ_max·V_x/v_μ``
    per unit slip ratio), and saturates at the full-skid coefficient ``μ_max``. ``v_μ`` [m/s] is
    the skid velocity at which the friction reaches tanh(1) = 76 % of ``μ_max``; ``vertical`` the
    tyre's vertical load ``V`` [N].

    Notes
    -----
    The cap of 0.8 is 14 CFR §25.473(e)'s, which lets the coefficient depend on the skid velocity
    and the tyre pressure but need not exceed 0.8. ``μ_max`` is the scenario's ``tyre_friction``,
    an input, not derived from a source: it does not depend on the tyre pressure, and the skid
    velocity enters only through the ``tanh`` rise, whose ``v_μ`` is an assumed scale, not a
    measured one. No published dry-runway formula for the peak coefficient against inflation
    pressure was at hand to cite equation by equation: NASA TN D-4406 (Horne, Yager and Taylor,
    1968) discusses the effect of inflation pressure on dry-runway braking, and ESDU 23002 and
    Transport Canada TP 14289E (Balkwill, ESDU, 2003) model dry-runway braking with the pressure
    as an input, but none was read here; 14 CFR §25.109(c)(1) tabulates the maximum braking
    coefficient against tyre pressure and ground speed for *wet* runways only. NASA TR R-20
    (Sawyer and Kolnick, 1959) measured the maximum and full-skid coefficients of a C-123B's
    tyres on dry and wet concrete and asphalt at 12 to 115 kt; its values were not checked here
    and the default 0.8 is the regulation's ceiling, not a figure taken from it.
    """
    mu = min(mu_max, FRICTION_CAP) * math.tanh(skid / skid_scale)
    drag = mu * vertical
    return drag, drag * skid


#: The wheel speed [rad/s] over which a brake's torque fades as the wheel stops: a brake holds, never reverses.
BRAKE_SPEED = 1.0


@njit(**_JIT)
def cornering_force(mu_max, stiffness, vertical, slip_angle):
    """Side force on the tyre [N], across its wheel and against its slip (SPEC §8): ``−μ·V·tanh(C·α/μ)``.

    ``α`` [rad] the slip angle (the contact's velocity across the wheel over its velocity along it),
    ``C`` [1/rad] the cornering stiffness per unit vertical load ``V`` [N]: the force grows as
    ``C·V·α`` at small angles and saturates at the friction limit ``μ·V``, ``μ = min(μ_max, 0.8)``
    as for the drag; none without friction.
    """
    mu = min(mu_max, FRICTION_CAP)
    return -mu * vertical * math.tanh(stiffness * slip_angle / mu) if mu > 0.0 else 0.0


@njit(**_JIT)
def wheel_torque(rolling_resistance, vertical, radius, brake, omega):
    """Torque against a wheel's spin [N·m] and the power it dissipates [W] (SPEC §8).

    The tyres' rolling resistance ``μ_r·V·r`` at the vertical load ``V`` [N] and rolling radius
    ``r`` [m] (a drag ``μ_r·V`` at the contact once the wheel rolls), and a brake's torque
    ``T·tanh(ω/ω_b)`` [N·m], which fades over ``BRAKE_SPEED`` as the wheel stops, so that a
    brake holds a wheel but never turns it backwards.
    """
    torque = rolling_resistance * vertical * radius + brake * math.tanh(omega / BRAKE_SPEED)
    return torque, torque * omega


@njit(**_JIT)
def lift_factor(t, decay_time, start, end):
    """``λ(t) = λ_end + (λ_start − λ_end)·max(0, 1 − t/T_decay)``: lift as a fraction of the weight at ``t`` [s] (SPEC §7)."""
    return end + (start - end) * max(0.0, 1.0 - t / decay_time)


@lru_cache(maxsize=None)
def on_arrays(law):
    """A scalar law of this module applied element by element to arrays (broadcast), for numpy callers.

    ``on_arrays(gas_force)(s, area, p0, v0, n, ATMOSPHERIC_PRESSURE)`` with ``s`` of any
    shape returns an array of that shape (a tuple of arrays for a law that returns two values).
    """
    return np.vectorize(law)


# ----------------------------------------------------------------------------- coefficients (numpy)
def actuator_coefficients(active, ka, kb, cd, w, rho, psh, psl):
    """Flow per metre of valve ``qc`` [m²/s] and ``c1``, ``c2`` of ``f = c1 l + c2 l|l|`` [N/m, N/m²].

    The actuator force ``f = ka·Q + kb·Q·|Q|`` with the servo-valve flow
    ``Q = cd·w·l·sqrt((psh − psl)/rho) = qc·l`` (SPEC §2) gives ``c1 = ka·qc`` and ``c2 = kb·qc²``.

    Parameters
    ----------
    active : array_like of bool, shape (n, 3)
        Gears with an actuator; the others get zeros.
    ka, kb, cd, w, rho : array_like, shape (n,)
        Actuator constants of each design.
    psh, psl : array_like, shape (n, 3)
        Supply and return pressures of each gear [Pa].

    Returns
    -------
    qc, c1, c2 : ndarray, shape (n, 3)
    """
    active = np.asarray(active, dtype=bool)
    col = [np.asarray(x, dtype=float)[:, None] for x in (ka, kb, cd, w, rho)]
    ka, kb, cd, w, rho = col
    dp = np.where(active, np.asarray(psh, dtype=float) - np.asarray(psl, dtype=float), 0.0)
    qc = np.where(active, cd * w * np.sqrt(np.maximum(dp, 0.0) / rho), 0.0)
    return qc, ka * qc, kb * qc * qc


def orifice_coefficient(oil_density, hydraulic_area, discharge_coefficient, orifice_area):
    """``ρ·Ah³/(2·(Cd·Ao)²)`` [kg/m]: the orifice force per ``ṡ·|ṡ|`` of an oleo strut (SPEC §7); arrays broadcast."""
    return oil_density * hydraulic_area ** 3 / (2.0 * (discharge_coefficient * orifice_area) ** 2)


def pin_slopes(stroke, area):
    """The slopes [m²/m] at the points of a metering pin's table of the monotone cubic through them (PCHIP).

    SciPy's ``PchipInterpolator`` (Fritsch and Carlson 1980, with the weighted harmonic mean of Fritsch
    and Butland 1984): where the table is monotone the interpolant is too, and it never overshoots.
    """
    from scipy.interpolate import PchipInterpolator
    return PchipInterpolator(np.asarray(stroke, dtype=float), np.asarray(area, dtype=float)).derivative()(stroke)


def orifice_area_for(coefficient, oil_density, hydraulic_area, discharge_coefficient):
    """Inverse of :func:`orifice_coefficient`: the orifice area [m²] that gives ``coefficient`` [kg/m]."""
    return hydraulic_area ** 1.5 * np.sqrt(oil_density / (2.0 * coefficient)) / discharge_coefficient


def gas_stiffness(stroke, piston_area, gas_pressure, gas_volume, polytropic_index):
    """``d gas_force / ds`` [N/m] at stroke ``s``: ``n·p0·Aa²·V0ⁿ/(V0 − Aa·s)ⁿ⁺¹`` (arrays broadcast)."""
    volume = gas_volume - piston_area * stroke
    return polytropic_index * gas_pressure * piston_area ** 2 * (gas_volume / volume) ** polytropic_index / volume


def stroke_at_gas_force(force, piston_area, gas_pressure, gas_volume, polytropic_index, outside):
    """Inverse of :func:`gas_force`: the stroke [m] at which the gas spring carries ``force`` [N] (arrays broadcast)."""
    pressure = force / piston_area + outside
    return gas_volume / piston_area * (1.0 - (gas_pressure / pressure) ** (1.0 / polytropic_index))


def textbook_stroke(weight, sink_speed, load, tyre_stiffness, efficiency, tyre_efficiency, gravity=GRAVITY):
    """The textbook stroke estimate ``S = E/(η·L)`` [m] (Currey 1988 ch. 5, Raymer 2018 §11.4, Eq. 11.14).

    ``E = ½·(W/g)·V² − η_t·L²/k_t``: the kinetic energy of the gear's share ``W`` of the
    weight at sink speed ``V``, less what the tyre (stiffness ``k_t``, efficiency
    ``η_t``) absorbs at the load ``L``, absorbed by the strut (efficiency ``η``) at that
    load. With ``L = N·W`` this is Raymer's ``V²/(2·g·η·N) − (η_t/η)·N·W/k_t``.

    Parameters
    ----------
    weight : float
        The gear's share of the weight ``W`` [N].
    sink_speed : float
        ``V`` [m/s].
    load : float
        The strut's design load ``L`` [N].
    tyre_stiffness : float
        ``k_t`` [N/m].
    efficiency, tyre_efficiency : float
        ``η`` of the shock absorber and ``η_t`` of the tyre.
    gravity : float, optional
        [m/s²].
    """
    energy = 0.5 * weight / gravity * sink_speed ** 2 - tyre_efficiency * load ** 2 / tyre_stiffness
    return energy / (efficiency * load)
