"""Independent reference solution with ``scipy.integrate.solve_ivp`` (Radau or LSODA).

Written apart from the kernel on purpose, from SPEC §1–§3 and §7 and the
validated configuration objects alone: it imports neither the model
(:class:`~activegear.model.TouchdownModel`, the packed arrays) nor the force laws
(:mod:`activegear.model.laws`), so that an error in either shows as a difference
(``tests/sim/test_reference.py`` checks its imports). Every law is written here a
second time, and

- writes the equations in the paper's generalized form ``M q̈ = −Bᵀ F_strut − F_tyre
  + F_gravity − Bᵀ f`` and solves the actuators' algebraic loop for the six
  generalized *accelerations* with a dense Newton iteration (``numpy.linalg.solve``,
  with backtracking) inside the right-hand side;
- treats contact as a hybrid system: each tyre is in contact or free, each end
  stop engaged or not, and the right-hand side of a mode is smooth. A terminal
  event on each switching function (``min(δ, kt·δ + ct·δ̇)`` for a tyre, the
  stroke past its limit, an oleo strut's top-out contact) ends the segment,
  the mode changes, and the adaptive implicit solver restarts there; the lift's
  kink at the end of its decay is a segment boundary too;
- integrates the ISO 2631-1 W_k filter as its analog state-space system and the
  energy integrals (dissipated, absorbed by lift, done by the actuators,
  hydraulic) as extra states, and computes every engineering measure from the
  samples in numpy.

It is slow and meant for tests and benchmarks.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator
from scipy.signal import lfilter

from activegear.config.schema import Aircraft, Design, Scenario
from activegear.constants import ATMOSPHERIC_PRESSURE, GRAVITY
from activegear.signals.comfort import wk_state_space
from activegear.signals.measures import itae as _itae
from activegear.signals.measures import peak as _peak
from activegear.signals.measures import rms as _rms

N_STATE = 26  # q, q̇, the W_k filter (8), dissipated energy, lift work, actuator work, hydraulic energy (3)
_FILTER = slice(12, 20)
_DISS, _LIFT, _ACT = 20, 21, 22
_HYD = slice(23, 26)
#: with a forward speed (SPEC §8) fourteen more: wheel speeds (3), axle fore-aft deflections (3) and rates (3), ground
#: work, the body's forward and sideways speeds, its heading and yaw rate; then the axles' lateral deflections (3)
#: and rates (3)
N_ROLLING = 46
_OMEGA, _AFT, _AFT_V, _GROUND, _SURGE, _SWAY, _YAW, _YAW_RATE = (slice(26, 29), slice(29, 32), slice(32, 35), 35, 36,
                                                                37, 38, 39)
_LAT, _LAT_V = slice(40, 43), slice(43, 46)
#: 14 CFR §25.473(e): the tyre-runway friction coefficient need not exceed 0.8
_FRICTION_CAP = 0.8
#: SPEC §7: an end stop's default stiffness is 100 times the strut's at full extension (an oleo strut's
#: top-out stop too); an oleo strut's bottom stop ten times its gas spring's at full stroke (metal to metal).
_STOP_FACTOR = 100.0
_OLEO_STOP_FACTOR = 10.0
#: the top-out stop's damping, as a fraction of critical with the gear's unsprung mass on it
_TOP_OUT_DAMPING_RATIO = 0.5


class _Model:
    def __init__(self, aircraft: Aircraft, scenario: Scenario, design: Design):
        ac, sc = aircraft, scenario
        a, b, d, e = ac.nose_gear_arm, ac.main_gear_arm, ac.left_gear_arm, ac.right_gear_arm
        # SPEC §1: rd = G [z, θ, φ] − [z1, z2, z3]
        G = np.array([[1.0, -a, -(d - e)], [1.0, b, -d], [1.0, b, e]])
        self.B = np.hstack([G, -np.eye(3)])
        um = ac.unsprung_mass
        self.m = np.array([ac.sprung_mass * sc.mass_factor, ac.pitch_inertia, ac.roll_inertia, um.nose, um.left,
                           um.right])
        self.physical = sc.model == "physical"
        self.sequential = sc.touchdown == "sequential" and not self.physical
        self.kt = np.array(ac.tyre_stiffness.as_tuple())
        self.ct = np.array(ac.tyre_damping.as_tuple()) if self.physical else np.zeros(3)
        gears = [design.gear(i) for i in range(3)]
        act = design.actuator

        def per_gear(get):
            return np.array([float(get(g)) for g in gears])

        self.active = np.array([g.active for g in gears])
        self.oleo = np.array([g.type == "oleo" for g in gears])
        self.ks = per_gear(lambda g: 0.0 if math.isnan(g.ks) else g.ks)
        self.cs = per_gear(lambda g: 0.0 if math.isnan(g.cs) else g.cs)
        self.kp, self.ki, self.kd = (per_gear(lambda g, k=k: getattr(g, k) if g.active else 0.0)
                                     for k in ("kp", "ki", "kd"))
        self.dp = per_gear(lambda g: g.psh - g.psl if g.active else 0.0)
        # SPEC §2: Q = Cd·w·l·sqrt((psh − psl)/ρ) = qc·l, f = ka·Q + kb·Q·|Q|
        self.qc = np.where(self.active, act.cd * act.w * np.sqrt(np.maximum(self.dp, 0.0) / act.rho), 0.0)
        self.ka, self.kb = act.ka, act.kb
        with np.errstate(divide="ignore"):
            self.lmax = np.minimum(act.valve_limit, np.where(self.qc > 0, act.flow_limit / self.qc, np.inf))
        self.fmax = np.full(3, act.force_limit)
        self.stroke = per_gear(lambda g: g.stroke)
        o = [g.oleo for g in gears]
        self.area = np.array([x.piston_area if x else 0.0 for x in o])
        self.p0 = np.array([x.gas_pressure if x else 0.0 for x in o])
        self.v0 = np.array([x.gas_volume if x else 1.0 for x in o])
        self.n = np.array([x.polytropic_index if x else 1.0 for x in o])
        # SPEC §7: ρ·Ah³/(2·(Cd·Ao)²), the rebound orifice's area where it is given
        self.orifice = np.array([x.oil_density * x.hydraulic_area ** 3 / (2 * (x.discharge_coefficient
                                 * x.orifice_area) ** 2) if x else 0.0 for x in o])
        self.rebound = np.array([x.oil_density * x.hydraulic_area ** 3 / (2 * (x.discharge_coefficient
                                 * (x.orifice_area if math.isnan(x.rebound_orifice_area) else x.rebound_orifice_area))
                                 ** 2) if x else 0.0 for x in o])
        # a metering pin: the compression orifice's area along the stroke, a monotone cubic through its table
        self.pins = [PchipInterpolator(x.metering_pin.stroke, x.metering_pin.area) if x and x.metering_pin else None
                     for x in o]
        self.pin_ends = [(float(pin.x[0]), float(pin.x[-1])) if pin is not None else None for pin in self.pins]
        self.pin_factor = np.array([x.oil_density * x.hydraulic_area ** 3 / (2 * x.discharge_coefficient ** 2)
                                    if x else 0.0 for x in o])
        self.mu = np.array([x.friction if x else 0.0 for x in o])
        self.v_eps = np.array([x.friction_velocity if x else 1.0 for x in o])
        gas_stiffness0 = self.n * self.p0 * self.area ** 2 / self.v0  # d(gas force)/ds at s = 0
        with np.errstate(invalid="ignore"):  # a linear strut has no gas (and maybe no stroke)
            left = self.v0 - self.area * self.stroke  # the gas volume at full stroke
            gas_stiffness_full = self.n * self.p0 * self.area ** 2 * self.v0 ** self.n / left ** (self.n + 1.0)
        default_stop = np.where(self.oleo, _OLEO_STOP_FACTOR * (self.ks + gas_stiffness_full),
                                _STOP_FACTOR * (self.ks + gas_stiffness0))
        self.k_stop = np.array([k if math.isnan(g.stop_stiffness) else g.stop_stiffness
                                for g, k in zip(gears, default_stop)])
        self.g = GRAVITY if self.physical else 0.0
        # SPEC §7: at rd = 0 the top-out stop holds the gas preload and the hanging gear; it lets go at rd = top
        self.k_top = np.array([_STOP_FACTOR * (k + k0) if x is None or math.isnan(x.top_out_stiffness)
                               else x.top_out_stiffness for x, k, k0 in zip(o, self.ks, gas_stiffness0)])
        self.top = np.where(self.oleo, (self.area * (self.p0 - ATMOSPHERIC_PRESSURE) + self.m[3:] * self.g)
                            / self.k_top, 0.0)
        self.c_top = np.where(self.oleo, 2.0 * _TOP_OUT_DAMPING_RATIO * np.sqrt(self.k_top * self.m[3:]), 0.0)
        self.lift_weight = (self.m[0] + self.m[3:].sum()) * self.g
        self.lift_decay_time, self.lift_start, self.lift_end = sc.lift_decay_time, sc.lift_start, sc.lift_end
        self.seat = sc.seat_x
        # SPEC §8: with a forward speed the wheels spin up and the gears bend fore-aft
        self.rolling = self.physical and sc.forward_speed > 0.0
        self.n_state = N_ROLLING if self.rolling else N_STATE
        self.speed = sc.forward_speed
        self.mu_max, self.skid_scale = min(sc.tyre_friction, _FRICTION_CAP), sc.skid_velocity
        self.resistance = sc.rolling_resistance
        self.brake = np.array([0.0, sc.brake_torque, sc.brake_torque])  # the main gears' brakes
        self.rotary = np.array(ac.wheels.as_tuple()) * np.array(ac.wheel_inertia.as_tuple())  # wheels·I per gear
        self.radius = np.array(ac.rolling_radius.as_tuple())
        self.k_aft, self.c_aft, self.m_aft = (np.array(getattr(ac, f).as_tuple()) for f in
                                              ("fore_aft_stiffness", "fore_aft_damping", "fore_aft_mass"))
        self.k_lat, self.c_lat, self.m_lat = (np.array(getattr(ac, f).as_tuple()) for f in
                                              ("lateral_stiffness", "lateral_damping", "lateral_mass"))
        self.arm = ac.cg_height  # the runway below the centre of gravity, where the drag acts
        self.corner = np.array(ac.cornering_stiffness.as_tuple())
        self.yaw_inertia = ac.yaw_inertia
        # each gear's contact ahead of the centre of gravity and to its right (SPEC §1's G)
        self.x_gear, self.y_gear = np.array([a, -b, -b]), np.array([-(d - e), -d, e])
        self.wk = wk_state_space()
        # initial state (SPEC §3, §7)
        y0 = np.zeros(12)
        y0[[6, 9, 10, 11]] = sc.sink_speed
        drop = G @ np.array([0.0, math.radians(sc.pitch_deg), math.radians(sc.roll_deg)])
        if self.physical:
            y0[1:3] = math.radians(sc.pitch_deg), math.radians(sc.roll_deg)
            y0[3:6] = drop
            self.runway = np.full(3, drop.max())
        elif self.sequential:
            self.runway = drop.max() - drop
        else:
            y0[1:3] = math.radians(sc.pitch_deg), math.radians(sc.roll_deg)
            self.runway = np.zeros(3)
        self.y0 = np.zeros(self.n_state)  # the wheels at rest, the axles undeflected
        self.y0[:12] = y0
        if self.rolling:
            self.y0[_SURGE], self.y0[_SWAY], self.y0[_YAW] = self.speed, sc.drift_speed, math.radians(sc.crab_angle)
        self.energy0 = 0.5 * float(self.m @ y0[6:] ** 2) - self.g * float(self.m[0] * y0[0] + self.m[3:] @ y0[3:6])
        if self.rolling:  # the drift, in the frame moving at the forward speed
            self.energy0 += 0.5 * (self.m[0] + self.m_lat.sum()) * sc.drift_speed ** 2
        self.guess = np.zeros(6)
        self.eye = np.eye(6)
        self._switching = (None, None)
        # modes: tyre in contact, bottom stop engaged, top-out stop engaged (a paper tyre is always in contact,
        # or, with sequential touchdown, pushes only until it has met the runway: then it is "latched")
        self.contact = np.ones(3, dtype=bool)
        self.bottom = np.zeros(3, dtype=bool)
        self.topout = np.zeros(3, dtype=bool)
        self.latched = np.full(3, not self.sequential)

    # ------------------------------------------------------------------ forces of the current mode
    def lift(self, t):
        """SPEC §7: ``λ(t)·(M + m1 + m2 + m3)·g``."""
        decay = max(0.0, 1.0 - t / self.lift_decay_time)
        return (self.lift_end + (self.lift_start - self.lift_end) * decay) * self.lift_weight

    def gas(self, rd):
        """Polytropic gas spring of each oleo strut (SPEC §7), 0 elsewhere."""
        pressure = self.p0 * (self.v0 / (self.v0 - self.area * rd)) ** self.n
        return np.where(self.oleo, self.area * (pressure - ATMOSPHERIC_PRESSURE), 0.0)

    def gas_energy(self, rd):
        """``∫₀ʳᵈ gas ds`` of each oleo strut, in closed form (``p·Vⁿ = const``)."""
        volume = self.v0 - self.area * rd
        with np.errstate(divide="ignore", invalid="ignore"):
            isothermal = -self.p0 * self.v0 * np.log(volume / self.v0)
            polytropic = self.p0 * self.v0 * ((self.v0 / volume) ** (self.n - 1.0) - 1.0) / (self.n - 1.0)
        work = np.where(self.n == 1.0, isothermal, polytropic) - self.area * ATMOSPHERIC_PRESSURE * rd
        return np.where(self.oleo, work, 0.0)

    def actuator(self, l):
        """SPEC §2: ``f = ka·Q + kb·Q·|Q|`` with ``Q = qc·l``, held within the force limit, and ``df/dl``."""
        flow = self.qc * l
        f = self.ka * flow + self.kb * flow * np.abs(flow)
        slope = self.qc * (self.ka + 2.0 * self.kb * np.abs(flow))
        return np.minimum(np.maximum(f, -self.fmax), self.fmax), slope * (np.abs(f) <= self.fmax)

    def tyre(self, q, qd):
        """Tyre forces, their compression and the power their damping dissipates, in the current mode."""
        delta = q[3:] - self.runway
        if not self.physical:
            squeeze = np.where(self.latched, delta, np.maximum(delta, 0.0))
            return self.kt * squeeze, squeeze, np.zeros(3)
        force = np.where(self.contact, self.kt * delta + self.ct * qd[3:], 0.0)
        return force, delta, (force - self.kt * np.maximum(delta, 0.0)) * qd[3:]

    def strut(self, rd, rv):
        """Strut forces without the actuators and the power they dissipate, in the current mode."""
        force = self.ks * rd + self.cs * rv
        dissipated = self.cs * rv ** 2
        if self.physical:
            force = force + np.where(self.bottom, self.k_stop * (rd - self.stroke), 0.0)
            # the top-out contact pushes the piston in: deflection top − rd, damped, never pulling
            # its damping in proportion to the deflection, c_top at the deflection it has at rd = 0
            damping = self.c_top * (self.top - rd) / np.where(self.oleo, self.top, 1.0)
            contact = np.where(self.topout, self.k_top * (self.top - rd) - damping * rv, 0.0)
            force = force - contact
            # out of contact with deflection left (its damper let go first) the contact's elastic energy is released
            # into its damper, as laws.tyre_force counts it: (0 − k_top·(top − rd)⁺)·(−ṡ)
            released = self.k_top * np.maximum(self.top - rd, 0.0) * rv
            dissipated = dissipated + np.where(self.topout, damping * rv * rv, np.where(self.oleo, released, 0.0))
        if self.oleo.any():
            gas = self.gas(rd)
            # the orifice: c ṡ² in compression, -c_r ṡ² in rebound
            compression = self.orifice.copy()
            for i, pin in enumerate(self.pins):
                if pin is not None:  # held at its end values outside its table
                    lo, hi = self.pin_ends[i]
                    area = float(pin(min(max(float(rd[i]), lo), hi)))
                    compression[i] = self.pin_factor[i] / area ** 2
            orifice = np.where(rv >= 0.0, compression * rv ** 2, -self.rebound * rv ** 2)
            friction = self.mu * np.abs(gas) * np.tanh(rv / self.v_eps)
            force = force + gas + orifice + friction
            dissipated = dissipated + orifice * rv + friction * rv
        return force, dissipated

    def switching(self, y):
        """Switching functions of the modes (positive: tyre in contact, stop engaged), shape (9,)."""
        key = y.tobytes()  # the nine event functions ask for the same state in turn
        if key != self._switching[0]:
            self._switching = (key, self._switching_functions(y))
        return self._switching[1]

    def _switching_functions(self, y):
        q, qd = y[:6], y[6:12]
        delta = q[3:] - self.runway
        rd, rv = self.B @ q, self.B @ qd
        # a tyre (or the top-out contact) touches at δ = 0 already (where its damper may push at once), hence the
        # hair below zero
        return np.concatenate([np.minimum(delta + 1e-15, self.kt * delta + self.ct * qd[3:]), rd - self.stroke,
                               np.where(self.oleo, np.minimum(self.top - rd + 1e-15,
                                                              (self.top - rd) * (self.k_top - self.c_top * rv
                                                                                 / np.where(self.oleo, self.top, 1.0))),
                                        -1.0)])

    def set_modes(self, on):
        self.contact, self.bottom, self.topout = on[:3].copy(), on[3:6].copy(), on[6:].copy()

    # ------------------------------------------------------------------ right-hand side
    def _solve(self, t, y):
        """The accelerations at time ``t`` and state ``y`` in the current mode, and what the rates and channels need."""
        q, qd = y[:6], y[6:12]
        ft, delta, tyre_dissipated = self.tyre(q, qd)
        rd, rv = self.B @ q, self.B @ qd
        fp, strut_dissipated = self.strut(rd, rv)
        base = -self.B.T @ fp
        base[3:] -= ft
        lift = self.lift(t) if self.physical else 0.0
        base[0] += self.m[0] * self.g - lift
        base[3:] += self.m[3:] * self.g
        if self.rolling:  # the ground loads at the runway, below the centre of gravity, pitch and roll the body
            fx, fy = self.ground_loads(y, ft)[:2]
            base[1] += self.arm * fx.sum()
            base[2] -= self.arm * fy.sum()
        command = self.kp * rv + self.ki * rd  # the valve command without its acceleration term

        def valve(qdd):
            return np.minimum(np.maximum(command + self.kd * (self.B @ qdd), -self.lmax), self.lmax)

        def force(qdd):
            return self.actuator(valve(qdd))[0]

        # unknown: the generalized accelerations, M q̈ = base - Bᵀ f(q̈)
        qdd = base / self.m
        f = np.zeros(3)
        if self.active.any():
            def jac(a):
                u = command + self.kd * (self.B @ a)
                slope = self.actuator(np.minimum(np.maximum(u, -self.lmax), self.lmax))[1] * (np.abs(u) <= self.lmax)
                return self.eye + (self.B.T * (slope * self.kd)) @ self.B / self.m[:, None]

            def resid(a):
                return a - (base - self.B.T @ force(a)) / self.m

            # Newton with backtracking: the limits make the residual piecewise smooth
            qdd = self.guess.copy()
            r = resid(qdd)
            size = math.sqrt(r @ r)
            for _ in range(200):
                step = np.linalg.solve(jac(qdd), r)
                alpha = 1.0
                while True:
                    trial = qdd - alpha * step
                    r_trial = resid(trial)
                    size_trial = math.sqrt(r_trial @ r_trial)
                    if size_trial < size or alpha < 1e-6:
                        break
                    alpha *= 0.5
                qdd, r, size = trial, r_trial, size_trial
                if np.max(np.abs(alpha * step)) <= 1e-13 * (1.0 + np.max(np.abs(qdd))):
                    break
            else:
                raise RuntimeError("reference: algebraic loop not solved in 200 Newton steps")
            self.guess = qdd
            f = force(qdd)
        l = valve(qdd) if self.active.any() else np.zeros(3)
        u = qdd[0] - self.seat * qdd[1]
        return q, qd, qdd, rd, rv, fp, ft, f, l, delta, lift, u, strut_dissipated.sum() + tyre_dissipated.sum()

    def _rates(self, y, qd, rv, f, l, lift, u, dissipated):
        A, Bf, _, _ = self.wk
        return dict(filter=A @ y[_FILTER] + Bf[:, 0] * u, diss=dissipated, lift=lift * qd[0], act=-(f * rv).sum(),
                    hyd=self.qc * np.abs(l) * self.dp)

    def parts(self, t, y):
        """Accelerations and every channel at time ``t`` and state ``y``, in the current mode."""
        q, qd, qdd, rd, rv, fp, ft, f, l, delta, lift, u, dissipated = self._solve(t, y)
        rates = self._rates(y, qd, rv, f, l, lift, u, dissipated)
        _, _, C, D = self.wk
        xf = y[_FILTER]
        channels = dict(q=q, qd=qd, qdd=qdd, rd=rd, rv=rv, ra=self.B @ qdd, fs=fp + f, ft=ft, f=f, l=l,
                        flow=self.qc * l, delta=delta, n=1.0 - qdd[0] / GRAVITY, aw=float(C[0] @ xf + D[0, 0] * u),
                        power=self.qc * np.abs(l) * self.dp, lift=lift)
        if self.rolling:
            self.wheels(y, ft, rates, channels)
        return qdd, rates, channels

    def ground_loads(self, y, ft):
        """SPEC §8: each contact's velocity over the runway, forward ``u − ẋ + h·θ̇ − y_i·ψ̇`` and sideways
        ``v + ẏ + x_i·ψ̇ − h·φ̇`` (``ẏ`` the axle's lateral bending rate), resolved along the wheel (heading ψ) and
        across it; the drag ``μ(v_s)·V`` aft along the wheel at the skid velocity ``v_s`` (along, less the rim speed), the side force
        ``−μ·V·tanh(C·α/μ)`` across it at the slip angle ``α``. Returns the loads on the aircraft in runway axes
        (forward, right), the drag, the side force, the skid velocity and the velocity across the wheel."""
        psi = y[_YAW]
        vx = y[_SURGE] - y[_AFT_V] + self.arm * y[7] - self.y_gear * y[_YAW_RATE]
        vy = y[_SWAY] + y[_LAT_V] + self.x_gear * y[_YAW_RATE] - self.arm * y[8]
        along, across = vx + psi * vy, vy - psi * vx
        skid = along - y[_OMEGA] * self.radius
        drag = self.mu_max * np.tanh(skid / self.skid_scale) * ft
        side = (-self.mu_max * ft * np.tanh(self.corner * np.arctan2(across, along) / self.mu_max)
                if self.mu_max > 0.0 else np.zeros(3))
        return -drag - psi * side, side - psi * drag, drag, side, skid, across

    def wheels(self, y, ft, rates, channels):
        """SPEC §8: the drag spins the wheel, ``wheels·I·ω̇ = D·r − T``, and bends the gear aft, its axle's effective
        mass moving with the body's surge, ``m_x·(u̇ − ẍ) = k_x·x + c_x·ẋ + F_x``; the bending decelerates the body,
        ``M·u̇ = −Σ(k_x·x + c_x·ẋ)``; the sideways loads bend the gear sideways, ``m_y·(v̇ + ÿ) = F_y − k_y·y − c_y·ẏ``
        (``y`` right), the lateral bending moves the body sideways, ``M·v̇ = Σ(k_y·y + c_y·ẏ)``, and the loads turn it,
        ``I_ψ·ψ̈ = Σ(x_i·F_y − y_i·F_x)``. (The loads' pitching and rolling moments are in the accelerations.)"""
        omega, x, xd = y[_OMEGA], y[_AFT], y[_AFT_V]
        fx, fy, drag, side, skid, across = self.ground_loads(y, ft)
        # rolling resistance μ_r·V·r and a brake that fades over 1 rad/s as the wheel stops
        torque = self.resistance * ft * self.radius + self.brake * np.tanh(omega / 1.0)
        bending = self.k_aft * x + self.c_aft * xd
        surge = -bending.sum() / self.m[0]
        w, wd = y[_LAT], y[_LAT_V]
        sideways = self.k_lat * w + self.c_lat * wd
        sway = sideways.sum() / self.m[0]
        rates.update(omega=(drag * self.radius - torque) / self.rotary, aft=xd,
                     aft_v=surge - (fx + bending) / self.m_aft, ground=-self.speed * fx.sum(), surge=surge,
                     sway=sway, yaw_rate=float(self.x_gear @ fy - self.y_gear @ fx) / self.yaw_inertia,
                     lat=wd, lat_v=(fy - sideways) / self.m_lat - sway)
        rates["diss"] += float(drag @ skid - side @ across + self.c_aft @ xd ** 2 + self.c_lat @ wd ** 2
                               + torque @ omega)
        outboard = np.array([1.0, -1.0, 1.0])
        channels.update(drag=-fx, side=fy * outboard, wheel=omega, aft=x, lateral=w * outboard,
                        ground_work=y[_GROUND])

    def rhs(self, t, y):
        if self.rolling:  # the wheels' rates need the tyre forces of the channels
            qdd, r, _ = self.parts(t, y)
        else:  # no channels: solve_ivp's calls
            _, qd, qdd, _, rv, _, _, f, l, _, lift, u, dissipated = self._solve(t, y)
            r = self._rates(y, qd, rv, f, l, lift, u, dissipated)
        dy = np.empty(self.n_state)
        dy[:6] = y[6:12]
        dy[6:12] = qdd
        dy[_FILTER] = r["filter"]
        dy[_DISS], dy[_LIFT], dy[_ACT] = r["diss"], r["lift"], r["act"]
        dy[_HYD] = r["hyd"]
        if self.rolling:
            dy[_OMEGA], dy[_AFT], dy[_AFT_V], dy[_GROUND] = r["omega"], r["aft"], r["aft_v"], r["ground"]
            dy[_SURGE], dy[_SWAY], dy[_YAW], dy[_YAW_RATE] = r["surge"], r["sway"], y[_YAW_RATE], r["yaw_rate"]
            dy[_LAT], dy[_LAT_V] = r["lat"], r["lat_v"]
        return dy

    def energies(self, y, channels):
        """Kinetic, potential and stored energy, and the integrals, at a sampled state."""
        q, qd = y[:6], y[6:12]
        kinetic = 0.5 * float(self.m @ qd ** 2)
        potential = -self.g * float(self.m[0] * q[0] + self.m[3:] @ q[3:])
        rd = channels["rd"]
        spring = 0.5 * float(self.ks @ rd ** 2)
        if self.physical:
            over = np.maximum(rd - self.stroke, 0.0)
            # the top-out contact's deflection, from the one it has at rd = 0
            contact = np.where(self.oleo, np.maximum(self.top - rd, 0.0) ** 2 - self.top ** 2, 0.0)
            spring += 0.5 * float(self.k_stop @ over ** 2 + self.k_top @ contact)
            spring += 0.5 * float(self.kt @ np.maximum(channels["delta"], 0.0) ** 2)
        else:
            spring += 0.5 * float(self.kt @ channels["delta"] ** 2)
        if self.oleo.any():
            spring += float(self.gas_energy(rd).sum())
        if self.rolling:  # the body's surge, the wheels' spin, the axles' fore-aft motion and the gears' bending,
            # in the frame moving at the touchdown's forward speed (where the runway does the work Σ D·V)
            surge = y[_SURGE] - self.speed
            kinetic += 0.5 * float(self.m[0] * (surge ** 2 + y[_SWAY] ** 2) + self.yaw_inertia * y[_YAW_RATE] ** 2
                                   + self.rotary @ y[_OMEGA] ** 2 + self.m_aft @ (surge - y[_AFT_V]) ** 2
                                   + self.m_lat @ (y[_SWAY] + y[_LAT_V]) ** 2)
            spring += 0.5 * float(self.k_lat @ y[_LAT] ** 2 + self.k_aft @ y[_AFT] ** 2)
        return dict(kinetic=kinetic, potential=potential, spring=spring, dissipated=y[_DISS], lift_work=y[_LIFT],
                    actuator_work=y[_ACT], hydraulic=y[_HYD].copy())


def _modes_after(model: _Model, t: float, y: np.ndarray, probe: float = 1e-6) -> np.ndarray:
    """Which modes hold just after ``t``: the sign of each switching function, or where it is zero, a moment later.

    The moment later is two explicit Euler steps of ``probe`` seconds, so that a
    function whose first derivative vanishes too (a strut at full extension at rest)
    is decided by its second.
    """
    g = model.switching(y)
    y1 = y + probe * model.rhs(t, y)
    y2 = y1 + probe * model.rhs(t + probe, y1)
    return np.where(np.abs(g) > 1e-8, g > 0, model.switching(y2) > 0)


def reference_solution(aircraft: Aircraft, scenario: Scenario, design: Design, *,
                       sample_rate: float = 1000.0, method: str = "Radau", rtol: float = 1e-10, atol: float = 1e-12):
    """Solve one touchdown with ``solve_ivp`` and sample every channel on the measure grid.

    Returns
    -------
    t : ndarray, shape (N+1,)
    channels : dict of str to ndarray
        ``q``, ``qd``, ``qdd`` (N+1, 6); ``rd``, ``rv``, ``ra``, ``fs``, ``ft``, ``f``,
        ``l``, ``flow``, ``delta`` (tyre compression), ``power``, ``hydraulic``
        (N+1, 3); ``n`` (load factor), ``aw`` (W_k weighted acceleration), ``lift``
        and the energies ``kinetic``, ``potential``, ``spring``, ``dissipated``,
        ``lift_work``, ``actuator_work``, ``residual`` (N+1,).
    """
    model = _Model(aircraft, scenario, design)
    n = int(round(scenario.duration * sample_rate))
    t = np.arange(n + 1) / sample_rate
    scale = np.full(model.n_state, atol)
    scale[_FILTER] = atol * 1e3
    scale[20:N_STATE] = atol * max(1.0, float(model.energy0))  # energies [J]
    if model.rolling:
        scale[_OMEGA] = atol * 1e3  # rad/s
        scale[_GROUND] = atol * max(1.0, float(model.energy0))
    breaks = [t[-1]]
    if model.physical and np.isfinite(model.lift_decay_time) and model.lift_decay_time < t[-1]:
        breaks.insert(0, model.lift_decay_time)
    if model.physical:
        model.set_modes(_modes_after(model, 0.0, model.y0))
    segments = []  # (t, y, modes) of each piece
    t0, y0 = 0.0, model.y0
    while t0 < t[-1]:
        t_stop = next(b for b in breaks if b > t0)
        events = []
        if model.physical:
            on = np.concatenate([model.contact, model.bottom, model.topout])
            for k in range(9):
                # a threshold a hair beyond zero, on the side the state leaves towards: a function that has
                # just crossed (and is zero to rounding) is not found crossing again at the segment's start
                def switch(_t, y, k=k, offset=1e-9 if on[k] else -1e-9):
                    return model.switching(y)[k] + offset
                switch.terminal, switch.direction = True, (-1.0 if on[k] else 1.0)
                events.append(switch)
        else:  # the paper's sequential touchdown: a terminal event latches each tyre when it meets the runway
            for i in range(3):
                if not model.latched[i]:
                    def touch(_t, y, i=i):
                        return y[3 + i] - model.runway[i]
                    touch.terminal, touch.direction = True, 1.0
                    events.append(touch)
        done = segments[-1][0][-1] if segments and segments[-1][0].size else -1.0
        grid = t[(t >= t0) & (t <= t_stop) & (t > done)]
        sol = solve_ivp(model.rhs, (t0, t_stop), y0, method=method, rtol=rtol, atol=scale, t_eval=grid,
                        max_step=0.01, events=events or None, dense_output=True)
        if not sol.success:
            raise RuntimeError(f"reference solver failed: {sol.message}")
        modes = (model.contact.copy(), model.bottom.copy(), model.topout.copy(), model.latched.copy())
        ys = np.array(sol.y).reshape(model.n_state, -1)
        if grid.size and grid[0] == t0:
            ys[:, 0] = y0  # the state itself, not the interpolant's rounding of it
        segments.append((np.asarray(sol.t), ys, modes))
        if sol.status == 1:  # an event: the mode changes there
            hit = next(k for k, te in enumerate(sol.t_events) if te.size)
            t0, y0 = float(sol.t_events[hit][0]), sol.y_events[hit][0]
            if model.physical:
                model.set_modes(_modes_after(model, t0, y0))
            else:
                open_gears = [i for i in range(3) if not model.latched[i]]
                model.latched[open_gears[hit]] = True
        else:  # a boundary (the end of the lift's decay): go on from the state there
            t0, y0 = t_stop, sol.sol(t_stop)
            if model.physical:
                model.set_modes(_modes_after(model, t0, y0))
    samples = []
    for ts, ys, (contact, bottom, topout, latched) in segments:
        model.contact, model.bottom, model.topout, model.latched = contact, bottom, topout, latched
        for k in range(ts.size):
            _, _, ch = model.parts(ts[k], ys[:, k])
            ch.update(model.energies(ys[:, k], ch))
            samples.append(ch)
    channels = {key: np.array([s[key] for s in samples]) for key in samples[0]}
    e = channels
    ground = e.get("ground_work", 0.0)  # the runway's work on the tyres (SPEC §8), with a forward speed
    channels["residual"] = float(model.energy0) + ground - (e["kinetic"] + e["potential"] + e["spring"]
                                                          + e["dissipated"] + e["lift_work"] - e["actuator_work"])
    return t, channels


def _measures(t, ch) -> dict[str, np.ndarray]:
    out = {}
    for key, x in ch.items():
        out[f"rms.{key}"] = _rms(x, axis=0)
        out[f"peak.{key}"] = _peak(x, axis=0)
        out[f"itae.{key}"] = _itae(t, x, axis=0)
    return out


def _engineering(t, ch, stroke) -> dict[str, np.ndarray]:
    dt = t[1] - t[0]
    fs, rd, ft = ch["fs"], ch["rd"], ch["ft"]
    pushing = ft > 0.0
    first = np.where(pushing.any(axis=0), pushing.argmax(axis=0), -1)
    efficiency = np.full(3, np.nan)
    for i in range(3):
        if first[i] < 0:
            continue
        s0 = rd[first[i], i]
        # the first compression ends where, 5 mm or more past touchdown, the stroke has fallen 1 mm (or 2 % of
        # the stroke used) below its maximum
        top = np.maximum.accumulate(rd[first[i]:, i])
        fell = (top - s0 >= 5e-3) & (rd[first[i]:, i] < top - np.maximum(1e-3, 0.02 * (top - s0)))
        end = first[i] + (fell.argmax() if fell.any() else fell.size)
        top, f = top[:end - first[i]], fs[first[i]:end, i]
        # the force over the growth of the running maximum of the stroke only
        work = np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(top))
        fmax, used = f.max(), top[-1] - s0
        efficiency[i] = work / (fmax * used) if fmax > 0 and used > 0 else np.nan
    start = pushing.any(axis=1).argmax() if pushing.any() else t.size
    window = (t >= t[min(start, t.size - 1)]) & (t <= t[min(start, t.size - 1)] + 4.0 + 0.5 * dt) & (start < t.size)
    # ISO 2631-1 Eq. 3: running mean square, exponential with a 1 s time constant, sampled
    decay = np.exp(-dt / 1.0)
    mean_square = lfilter([1.0 - decay], [1.0, -decay], ch["aw"] ** 2)
    touched = pushing.any(axis=1).cumsum() > 0
    airborne = (touched[:-1] & ~pushing[1:].any(axis=1)).sum() * dt
    kinetic0 = ch["kinetic"][0]
    change = np.abs(ch["potential"] - ch["potential"][0]).max()
    return {
        "load_factor_peak": ch["n"].max(),
        "strut_force_peak": fs.max(axis=0),
        "tyre_force_peak": ft.max(axis=0),
        "tyre_force_min": ft.min(axis=0),
        "stroke_max": rd.max(axis=0),
        "efficiency": efficiency,
        "bottomed": (rd > stroke).any(axis=0),
        "airborne_time": airborne,
        "wk_rms_acceleration": _rms(ch["aw"][window]) if window.any() else 0.0,
        "mtvv": np.sqrt(mean_square.max()),
        "vdv": (np.sum(ch["aw"] ** 4) * dt) ** 0.25,
        "energy_balance_error": np.abs(ch["residual"]).max() / (kinetic0 + change),
        "actuator_power_peak": ch["power"].max(axis=0),
        "actuator_energy": ch["hydraulic"][-1],
        "touchdown_time": np.where(first >= 0, t[np.maximum(first, 0)], np.inf),
    }


def reference_measures(aircraft: Aircraft, scenario: Scenario, design: Design, **kwargs) -> dict[str, np.ndarray]:
    """RMS, peak and ITAE of every reference channel, each an array over its components."""
    return _measures(*reference_solution(aircraft, scenario, design, **kwargs))


def reference_results(aircraft: Aircraft, scenario: Scenario, design: Design, **kwargs):
    """:func:`reference_measures` and the engineering measures of one reference solution.

    The engineering measures follow the definitions of :mod:`activegear.signals.engineering`,
    computed here in numpy from the samples; per-gear measures have shape (3,). Also
    ``touchdown_time`` (3,): the first sample at which each tyre pushes.
    """
    t, ch = reference_solution(aircraft, scenario, design, **kwargs)
    return _measures(t, ch), _engineering(t, ch, _Model(aircraft, scenario, design).stroke)
