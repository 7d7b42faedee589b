"""The touchdown model of a batch of designs on one aircraft and scenario, assembled once.

:class:`TouchdownModel` is the one description of the equations of motion that
every other part uses: the kernel's packing (``sim/_pack.py``), the independent
reference (``sim/reference.py``), the choice of the RK4 step and Ziegler–Nichols
tuning (both through :meth:`TouchdownModel.linearised`). Conventions are those
of SPEC §1–§3: ``q = [z, θ, φ, z1, z2, z3]``, z positive down, strut travel
``rd = B q`` positive in compression, SI units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from activegear.config.parameters import kernel_columns
from activegear.config.schema import GEARS, ROLLING_FIELDS, Actuator, Aircraft, Design, Scenario
from activegear.constants import ATMOSPHERIC_PRESSURE, GRAVITY
from activegear.errors import ConfigError, Violation
from activegear.model.aircraft import body_mass, kinematic_matrix
from activegear.model.design import DesignArrays
from activegear.model.linear import MAX_CONDITION, damp, mass_condition, state_matrix
from activegear.model.laws import (
    actuator_coefficients, gas_force, gas_stiffness, lift_factor, on_arrays, orifice_coefficient, pin_slopes,
    stroke_at_gas_force,
)
from activegear.model.oleo import static_strut_loads

#: Default end-stop stiffness, as a multiple of the strut's stiffness at full extension (SPEC §7).
STOP_FACTOR = 100.0
#: An oleo strut's default end stops: metal to metal, this many times the gas spring's stiffness at full
#: stroke (its stiffest), so that bottoming is a hard stop rather than a softer spring past the gas.
OLEO_STOP_FACTOR = 10.0
#: Damping ratio of an oleo strut's top-out stop with the gear's unsprung mass on it: the contact rings
#: at some hundred hertz; damped, it settles within milliseconds instead of ringing while the gear hangs.
TOP_OUT_DAMPING_RATIO = 0.5


def initial_state(B: np.ndarray, scenario: Scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Initial state ``[q, q̇]`` (12,), the tyres' heights above the runway (3,) [m] and the runway (3,).

    Every translational coordinate starts at the sink speed. A tyre's compression
    is ``z_i − runway_i``.

    - Paper model, simultaneous contact: the attitude is an initial displacement
      of the airframe and every tyre touches at t = 0 (runway 0).
    - Paper model, sequential contact: the attitude sets each tyre's height above
      the runway instead (the gears start at z_i = 0, runway at that height).
    - Physical model (SPEC §7): the airframe starts at its attitude with every
      strut at free length (``rd = 0``), so each gear hangs at ``z_i(0) = (B q)_i``
      of the body; the runway is where the lowest tyre just touches,
      ``max_j z_j(0)``, and the others are ``h_i = max_j z_j(0) − z_i(0)`` above it.
    """
    attitude = B[:, :3] @ np.array([0.0, scenario.pitch, scenario.roll])  # strut-top drop per gear
    y0 = np.zeros(12)
    y0[[6, 9, 10, 11]] = scenario.sink_speed
    gaps = attitude.max() - attitude
    if scenario.physical:
        y0[1], y0[2] = scenario.pitch, scenario.roll
        y0[3:6] = attitude
        runway = np.full(3, attitude.max())
    elif scenario.touchdown == "sequential":
        runway = gaps
    else:
        y0[1], y0[2] = scenario.pitch, scenario.roll
        gaps = runway = np.zeros(3)
    return y0, gaps, runway


@dataclass(frozen=True, eq=False)
class TouchdownModel:
    """Kinematics, inertia, struts, actuators and initial state of ``n`` designs.

    Attributes
    ----------
    B : ndarray, shape (3, 6)
        Kinematic matrix, ``rd = B q``.
    mass : ndarray, shape (6,)
        Diagonal of the mass matrix [kg, kg·m², kg·m², kg, kg, kg] (scenario's mass factor applied).
    loop : ndarray, shape (3, 3)
        ``B M⁻¹ Bᵀ`` [1/kg]: relative strut acceleration per unit strut force.
    columns : dict of str to ndarray or float
        Every parameter the parameter table packs as it is (its ``column``, see
        :mod:`activegear.config.parameters`), each also an attribute: a design's
        ``(n, 3)`` (``ks``, ``cs`` [N/m, N·s/m]; ``kp``, ``ki``, ``kd`` [s, 1, s²], zero
        where passive; ``stroke`` [m], inf: none; ``force_limit`` [N]; the oleo
        struts' ``piston_area``, ``gas_pressure``, ``gas_volume``, ``polytropic_index``,
        ``friction``, ``friction_velocity``, fill values elsewhere), the aircraft's
        ``(3,)`` (``tyre_stiffness`` [N/m], ``tyre_damping`` [N·s/m], zero in the
        paper's model) and the scenario's floats (``lift_decay_time``, ``lift_start``,
        ``lift_end``, ``seat_x``).
    active : ndarray of bool, shape (n, 3)
        Gears with an actuator.
    qc, c1, c2 : ndarray, shape (n, 3)
        Flow per metre of valve [m²/s] and the actuator force ``c1 l + c2 l|l|`` [N/m, N/m²].
    valve_limit : ndarray, shape (n, 3)
        Largest |valve displacement| [m] (inf: none), the flow limit included.
    y0 : ndarray, shape (n, 12)
        Initial states.
    tyre_gap : ndarray, shape (3,)
        Height of each tyre above the runway at t = 0 [m].
    runway : ndarray, shape (3,)
        Each tyre's compression is ``z_i − runway_i`` [m].
    sequential : bool
        Paper model: tyres meet the runway in turn (a tyre pushes only until it
        first touches, then stays in contact).
    physical : bool
        The physical touchdown (SPEC §7): gravity, lift decay, unilateral tyres, strut limits.
    rolling : bool
        The physical touchdown at a forward speed (SPEC §8): the wheels spin up, the gears bend fore-aft, the
        drag decelerates the body and pitches it about its centre of gravity.
    gravity : float
        [m/s²]; 0 in the paper's model.
    lift_weight : float
        Lift at touchdown, the whole aircraft's weight ``(M + m1 + m2 + m3)·g`` [N] (0 in the paper's model);
        lift is ``λ(t)·lift_weight`` (:meth:`lift_factor`).
    stop_stiffness : ndarray, shape (n, 3)
        The end stops' stiffness [N/m].
    top_out_stiffness : ndarray, shape (n, 3)
        An oleo strut's top-out stop [N/m] (0 for other struts).
    top_out_preload : ndarray, shape (n, 3)
        What an oleo strut's top-out stop carries at ``rd = 0`` [N]: the gas preload and the
        hanging gear's weight, so that the gear hangs on it in equilibrium (0 for other struts).
    top_out_damping : ndarray, shape (n, 3)
        The top-out stop's damping [N·s/m] at the deflection it has at ``rd = 0``:
        ``TOP_OUT_DAMPING_RATIO`` of critical with the gear's unsprung mass on the stop (0 for other struts).
    oleo : ndarray of bool, shape (n, 3)
        Oleo-pneumatic struts.
    orifice, rebound_orifice : ndarray, shape (n, 3)
        Orifice force per ``ṡ|ṡ|`` in compression and rebound [kg/m]; with a metering pin, the
        compression's at the pin's smallest area (its largest, for the choice of the step).
    pin : ndarray, shape (n, 3, 3, MAX_PIN_POINTS)
        Each metering pin's strokes [m], areas [m²] and PCHIP slopes [m²/m] at its points, the last
        repeated after the table's end (``DesignArrays.pin``); a strut without one: strokes 0, areas 1, slopes 0.
    pin_coefficient : ndarray, shape (n, 3)
        ``ρ·Ah³/(2·Cd²)`` [kg·m⁴/m]: the orifice force per ``ṡ|ṡ|`` is this over the pin's area squared; 0
        without a pin.
    pressure_drop : ndarray, shape (n, 3)
        ``psh − psl`` of the active gears [Pa] (hydraulic power ``|Q|·Δp``).
    energy0 : ndarray, shape (n,)
        Kinetic and potential energy at t = 0 [J] (potential 0 at z = 0).
    """

    aircraft: Aircraft
    scenario: Scenario
    B: np.ndarray
    mass: np.ndarray
    loop: np.ndarray
    columns: dict
    active: np.ndarray
    qc: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    valve_limit: np.ndarray
    y0: np.ndarray
    tyre_gap: np.ndarray
    runway: np.ndarray
    sequential: bool
    physical: bool
    rolling: bool
    gravity: float
    lift_weight: float
    stop_stiffness: np.ndarray
    top_out_stiffness: np.ndarray
    top_out_preload: np.ndarray
    top_out_damping: np.ndarray
    oleo: np.ndarray
    orifice: np.ndarray
    rebound_orifice: np.ndarray
    pin: np.ndarray
    pin_coefficient: np.ndarray
    pressure_drop: np.ndarray
    energy0: np.ndarray

    def __getattr__(self, name: str):
        """A parameter of :attr:`columns` by its name (``model.ks``, ``model.piston_area``)."""
        columns = self.__dict__.get("columns")
        if columns is not None and name in columns:
            return columns[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def with_columns(self, **values) -> "TouchdownModel":
        """The same model with some parameters of :attr:`columns` changed (``model.with_columns(kp=...)``).

        Parameters
        ----------
        **values : ndarray or float
            New values by column name, each of the shape the column has.

        Returns
        -------
        TouchdownModel
        """
        unknown = sorted(set(values) - set(self.columns))
        if unknown:
            raise KeyError(f"not columns of the model: {', '.join(unknown)}")
        return replace(self, columns={**self.columns, **values})

    @classmethod
    def build(cls, aircraft: Aircraft, scenario: Scenario,
              designs: Design | Sequence[Design] | DesignArrays) -> "TouchdownModel":
        """Assemble the model of a batch of designs (a single design is a batch of one)."""
        with np.errstate(all="ignore"):  # absurd values overflow here; the simulator flags their landings
            return cls._build(aircraft, scenario, designs)

    @classmethod
    def _build(cls, aircraft: Aircraft, scenario: Scenario, designs) -> "TouchdownModel":
        arrays = DesignArrays.of(designs)
        n = len(arrays)
        B = kinematic_matrix(aircraft)
        mass = body_mass(aircraft, scenario.mass_factor)
        g, a, active, oleo = arrays.gear, arrays.actuator, arrays.active, arrays.oleo
        if not scenario.physical:
            _paper_model_check(arrays, scenario)
        if scenario.rolling:
            _rolling_check(aircraft)
        elif scenario.physical and (scenario.drift_speed != 0.0 or scenario.crab_angle != 0.0):
            raise ConfigError(["scenario.forward_speed: a drift or a crab angle needs a forward speed"])
        qc, c1, c2 = actuator_coefficients(active, a["ka"], a["kb"], a["cd"], a["w"], a["rho"], g["psh"], g["psl"])
        y0, gaps, runway = initial_state(B, scenario)
        columns = parameter_columns(aircraft, scenario, arrays)
        per_gear = np.ones((1, 3))
        with np.errstate(divide="ignore", invalid="ignore"):
            # a flow limit is a valve limit: |Q| = qc·|l|
            valve_limit = np.minimum(a["valve_limit"][:, None] * per_gear,
                                     np.where(qc > 0, a["flow_limit"][:, None] / qc, np.inf))
            orifice = np.where(oleo, orifice_coefficient(g["oil_density"], g["hydraulic_area"],
                                                         g["discharge_coefficient"], g["orifice_area"]), 0.0)
            rebound = np.where(oleo, orifice_coefficient(g["oil_density"], g["hydraulic_area"],
                                                         g["discharge_coefficient"], g["rebound_orifice_area"]), 0.0)
            gas = (g["piston_area"], g["gas_pressure"], g["gas_volume"], g["polytropic_index"])
            gas0 = np.where(oleo, gas_stiffness(0.0, *gas), 0.0)
            gas_full = np.where(oleo, gas_stiffness(g["stroke"], *gas), 0.0)
        default_stop = np.where(oleo, OLEO_STOP_FACTOR * (g["ks"] + gas_full), STOP_FACTOR * (g["ks"] + gas0))
        stop = np.where(np.isnan(g["stop_stiffness"]), default_stop, g["stop_stiffness"])
        pin, pin_coefficient = _pins(arrays)
        orifice = np.where(pin_coefficient > 0, pin_coefficient / pin[:, :, 1].min(axis=-1) ** 2, orifice)
        gravity = GRAVITY if scenario.physical else 0.0
        preload = on_arrays(gas_force)(0.0, *gas, ATMOSPHERIC_PRESSURE) + mass[3:] * gravity
        preload = np.where(oleo, preload, 0.0)
        top = np.where(np.isnan(g["top_out_stiffness"]), STOP_FACTOR * (g["ks"] + gas0), g["top_out_stiffness"])
        top = np.where(oleo, top, 0.0)
        top_damping = np.where(oleo, 2.0 * TOP_OUT_DAMPING_RATIO * np.sqrt(top * mass[3:]), 0.0)
        total_mass = mass[0] + mass[3:].sum()
        with np.errstate(over="ignore", invalid="ignore"):  # an absurd sink speed: the kernel flags it
            energy0 = 0.5 * (mass * y0[6:] ** 2).sum() - gravity * (mass[0] * y0[0] + mass[3:] @ y0[3:6])
        if scenario.rolling:  # the drift of the body and the axles' lateral masses, in the frame moving at the
            # forward speed
            energy0 += 0.5 * (mass[0] + sum(aircraft.lateral_mass.as_tuple())) * scenario.drift_speed ** 2
        return cls(
            aircraft=aircraft, scenario=scenario, B=B, mass=mass, loop=(B / mass) @ B.T, columns=columns,
            active=active, qc=qc, c1=c1, c2=c2, valve_limit=valve_limit,
            y0=np.tile(y0, (n, 1)), tyre_gap=gaps, runway=runway,
            sequential=scenario.touchdown == "sequential" and not scenario.physical,
            physical=scenario.physical, rolling=scenario.rolling, gravity=gravity, lift_weight=total_mass * gravity,
            stop_stiffness=stop, top_out_stiffness=top, top_out_preload=preload, top_out_damping=top_damping,
            oleo=oleo, orifice=orifice, rebound_orifice=rebound, pin=pin, pin_coefficient=pin_coefficient,
            pressure_drop=np.where(active, g["psh"] - g["psl"], 0.0), energy0=np.full(n, energy0),
        )

    #: The attributes with one row per design (the others belong to the aircraft and the scenario), and
    #: the design parameters among the columns.
    PER_DESIGN = ("active", "qc", "c1", "c2", "valve_limit", "y0", "stop_stiffness", "top_out_stiffness",
                  "top_out_preload", "top_out_damping", "oleo", "orifice", "rebound_orifice", "pin", "pin_coefficient",
                  "pressure_drop", "energy0")
    PER_DESIGN_COLUMNS = tuple(p.column for p in kernel_columns() if p.kind == "design")

    def __len__(self) -> int:
        return self.active.shape[0]

    def take(self, rows) -> "TouchdownModel":
        """The designs ``rows`` (index array, slice or mask) as a model of their own."""
        columns = {**self.columns, **{name: self.columns[name][rows] for name in self.PER_DESIGN_COLUMNS}}
        return replace(self, columns=columns, **{name: getattr(self, name)[rows] for name in self.PER_DESIGN})

    @classmethod
    def concatenate(cls, models: Sequence["TouchdownModel"]) -> "TouchdownModel":
        """The designs of several models of one aircraft and scenario, in order, as one model."""
        columns = {**models[0].columns, **{name: np.concatenate([m.columns[name] for m in models])
                                           for name in cls.PER_DESIGN_COLUMNS}}
        return replace(models[0], columns=columns, **{name: np.concatenate([getattr(m, name) for m in models])
                                                      for name in cls.PER_DESIGN})

    @property
    def acting(self) -> np.ndarray:
        """Designs whose actuators can move, shape (n,): an actuator with zero gains never opens its valve."""
        return (self.active & ((self.kp != 0) | (self.ki != 0) | (self.kd != 0))).any(axis=1)

    def lift_factor(self, t):
        """``λ(t)``: lift as a fraction of the weight at time ``t`` [s] (SPEC §7); ``lift_start`` while ``t <= 0``."""
        return on_arrays(lift_factor)(t, self.lift_decay_time, self.lift_start, self.lift_end)

    def linearised(self, valve=0.0, *, stiffest: bool = False,
                   oleo_damping: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Each strut as a relative mass, damper and spring, the actuator linearised at ``valve``.

        With ``f ≈ slope·l`` and ``l = kp·rv + ki·rd + kd·ra`` an active strut acts as
        an extra damper ``slope·kp``, spring ``slope·ki`` and relative mass
        ``slope·kd``, where ``slope = c1 + 2·c2·|valve|`` is the actuator's force per
        metre of valve there. Exact for ``kb = 0`` without limits.

        An oleo strut (physical model) adds its gas spring's stiffness at the static
        stroke, its orifices' damping (compression at the sink speed, rebound at half
        of it) and its seal friction's slope at rest under the static load. With ``stiffest``, the strut's stiffest state instead: the gas
        at the end of its stroke and the end stops engaged (a strut with a stroke
        limit, every oleo strut). The simulator's step must be stable in both.
        Without ``oleo_damping`` the orifices and the seal friction are left out: a strut
        that strikes its bottom stop has almost stopped closing, so its orifice hardly damps the stop's ringing.

        Parameters
        ----------
        valve : float or ndarray, shape (n, 3)
            Valve displacement |l| [m] at which the quadratic term is linearised.
        stiffest : bool, optional
        oleo_damping : bool, optional

        Returns
        -------
        dm, dc, dk : ndarray, shape (n, 3)
            Relative mass [kg], damping [N·s/m] and stiffness [N/m] of each strut.
        """
        slope = self.c1 + 2.0 * self.c2 * valve
        dm, dc, dk = slope * self.kd, self.cs + slope * self.kp, self.ks + slope * self.ki
        if not self.physical:
            return dm, dc, dk
        gas = (self.piston_area, self.gas_pressure, self.gas_volume, self.polytropic_index)
        loads = np.array(static_strut_loads(self.aircraft, self.scenario.mass_factor))
        with np.errstate(all="ignore"):
            static = np.maximum(stroke_at_gas_force(loads, *gas, ATMOSPHERIC_PRESSURE), 0.0)
            at = np.where(np.isfinite(self.stroke), self.stroke, 0.0) if stiffest else static
            stiffness = np.where(self.oleo, gas_stiffness(at, *gas), 0.0)
        # compression at the sink speed, rebound (slower) at half of it; friction's slope at rest under the static load
        v = self.scenario.sink_speed
        orifice = np.maximum(2.0 * self.orifice * v, self.rebound_orifice * v)
        if oleo_damping:
            dc = dc + orifice + np.where(self.oleo, self.friction * loads / self.friction_velocity, 0.0)
        dk = dk + stiffness
        if stiffest:
            dk = dk + np.where(np.isfinite(self.stroke) | self.oleo, np.maximum(self.stop_stiffness,
                                                                                 self.top_out_stiffness), 0.0)
        return dm, dc, dk

    def state_matrices(self, dm, dc, dk) -> np.ndarray:
        """First-order matrices ``A`` with ``d/dt [q, q̇] = A [q, q̇]`` for struts ``dm, dc, dk`` (n, 3).

        Every tyre in contact, with its damping (physical model). Returns an array of
        shape (n, 12, 12), non-finite in the rows whose values are not finite or whose
        mass matrix is singular (see :func:`~activegear.model.linear.state_matrix`).
        """
        return state_matrix(self.mass, self.B, self.tyre_stiffness, dm, dc, dk,
                            self.tyre_damping if self.physical else None)

    def ill_conditioned(self, valve=0.0) -> np.ndarray:
        """Designs whose effective mass (body, unsprung masses and the struts' apparent mass ``slope·kd``) is
        singular in float64, shape (n,): its linearisation cannot be inverted."""
        return mass_condition(self.mass, self.B, self.linearised(valve)[0]) >= MAX_CONDITION

    def system_matrices(self, valve=0.0, *, stiffest: bool = False, oleo_damping: bool = True) -> np.ndarray:
        """:meth:`state_matrices` of the struts :meth:`linearised` at ``valve``, shape (n, 12, 12)."""
        return self.state_matrices(*self.linearised(valve, stiffest=stiffest, oleo_damping=oleo_damping))


def parameter_columns(aircraft: Aircraft, scenario: Scenario, arrays: DesignArrays) -> dict:
    """Every parameter the parameter table copies as it is into the model, by its ``column``.

    A design's parameter has shape (n, 3) (an actuator's is the same for the three
    gears), an aircraft's per-gear parameter (3,), a scenario's is a float. Where a
    parameter does not apply (``applies``: the gear has no oleo strut, no actuator; the
    model is the paper's) it holds its ``fill`` value.
    """
    where = {"oleo": arrays.oleo, "active": arrays.active, "physical": scenario.physical, "rolling": scenario.rolling}
    out = {}
    for p in kernel_columns():
        if p.kind == "design":
            value = arrays.actuator[p.name][:, None] * np.ones((1, 3)) if p.owner is Actuator else arrays.gear[p.name]
        elif p.kind == "aircraft":
            value = np.array(p.value(aircraft), dtype=float)
        else:
            value = p.value(scenario)
        out[p.column] = value if p.applies is None else np.where(where[p.applies], value, p.fill)
    return out


def _pins(arrays: DesignArrays) -> tuple[np.ndarray, np.ndarray]:
    """The metering pins' points and slopes, shape (n, 3, 3, MAX_PIN_POINTS), and their coefficients (n, 3)."""
    n, width = len(arrays), arrays.pin.shape[-1]
    pin = np.zeros((n, 3, 3, width))
    pin[:, :, 1] = 1.0
    has = np.isfinite(arrays.pin[:, :, 0, 0]) & arrays.oleo
    for r, i in zip(*np.nonzero(has)):
        stroke, area = arrays.pin[r, i]
        points = np.flatnonzero(np.diff(stroke) > 0).max() + 2  # the table's own points, before the padding
        slopes = pin_slopes(stroke[:points], area[:points])
        pin[r, i, :2] = stroke, area
        pin[r, i, 2] = np.pad(slopes, (0, width - points), mode="edge")
    g = arrays.gear
    coefficient = np.where(has, orifice_coefficient(g["oil_density"], g["hydraulic_area"], g["discharge_coefficient"],
                                                    1.0), 0.0)
    return pin, coefficient


def _paper_model_check(arrays: DesignArrays, scenario: Scenario) -> None:
    """The paper's model has no stroke limits, no oleo struts and no forward speed (SPEC §7, §8): say so rather than
    ignore them."""
    what = ("an oleo-pneumatic strut" if arrays.oleo.any()
            else "a strut stroke limit" if np.isfinite(arrays.gear["stroke"]).any()
            else "a forward speed" if scenario.forward_speed > 0.0
            else "a drift or a crab angle" if scenario.drift_speed != 0.0 or scenario.crab_angle != 0.0 else None)
    if what is not None:
        raise ConfigError(Violation.of_argument("model", "paper", f"{what} needs the physical model",
                                                '{expected} (scenario model = "physical"{flag[model]:, %s physical})'))


def _rolling_check(aircraft: Aircraft) -> None:
    """A forward speed spins the wheels and bends the gears fore-aft: every gear needs their parameters, and the
    drag pitches the body about its centre of gravity at its height (SPEC §8)."""
    missing = [f"aircraft.{name}.{gear}" for name in ROLLING_FIELDS
               for gear, value in zip(GEARS, getattr(aircraft, name).as_tuple()) if math.isnan(value)]
    # the ground loads' arm about the centre of gravity, and the body's resistance to yaw
    missing += [f"aircraft.{name}" for name in ("cg_height", "yaw_inertia") if math.isnan(getattr(aircraft, name))]
    if missing:
        raise ConfigError([f"{path}: missing (a forward speed spins the wheels and bends the gears)" for path in missing])


def natural_frequencies(aircraft: Aircraft, design: Design, mass_factor: float = 1.0):
    """Natural frequency [rad/s] and damping ratio of each mode of one design, actuators linearised at zero flow.

    Returns
    -------
    wn, zeta : ndarray, shape (n_modes,)
        Sorted by frequency; complex pairs appear once (see :func:`~activegear.model.linear.damp`).
    """
    scenario = Scenario(name="linearisation", mass_factor=mass_factor)
    return damp(TouchdownModel.build(aircraft, scenario, design).system_matrices()[0])
