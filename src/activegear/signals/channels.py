"""Names, units and kernel rows of every output channel.

The kernel computes 42 raw channels (rows ``C_*`` of ``signals/layout.py``). Two more are
scaled copies: bounce momentum ``M·ż`` and pitch momentum ``I_pitch·θ̇``. The
paper's tables report the *nose* gear's suspension travel and force; the short
names ``suspension_travel`` and ``suspension_force`` mean those.
"""

from __future__ import annotations

from dataclasses import dataclass

from activegear.signals import layout as K

GEAR_NAMES = ("nose", "left", "right")


@dataclass(frozen=True)
class Channel:
    """One output signal: its name, unit, raw kernel row and scale (``sprung_mass``, ``pitch_inertia`` or 1).

    Attributes
    ----------
    name : str
        The channel's name (``bounce_displacement``, ``suspension_force_nose``).
    unit : str
        Its SI unit (``m``, ``rad/s``, ``N``).
    row : int
        Its row in the simulator's raw recordings.
    scale : str
        The aircraft field the raw row is divided by (``sprung_mass``, ``pitch_inertia``), or ``""``.
    label : str
        A readable name for tables and figures.
    engineering : bool
        Whether it is one of the physical model's extra channels (lift, tyre and strut states).
    """

    name: str
    unit: str
    row: int
    scale: str = ""
    label: str = ""
    engineering: bool = False


def _build() -> dict[str, Channel]:
    ch: list[Channel] = []
    body = (("bounce", "m", "Bounce"), ("pitch", "rad", "Pitch"), ("roll", "rad", "Roll"))
    for k, (name, unit, label) in enumerate(body):
        ch.append(Channel(f"{name}_displacement", unit, K.C_Q + k, label=f"{label} displacement"))
        ch.append(Channel(f"{name}_velocity", f"{unit}/s", K.C_QD + k, label=f"{label} velocity"))
        ch.append(Channel(f"{name}_acceleration", f"{unit}/s²", K.C_QDD + k, label=f"{label} acceleration"))
    ch.append(Channel("bounce_momentum", "kg·m/s", K.C_QD + 0, "sprung_mass", "Bounce momentum"))
    ch.append(Channel("pitch_momentum", "kg·m²/s", K.C_QD + 1, "pitch_inertia", "Pitch momentum"))
    per_gear = (
        ("gear_displacement", "m", K.C_Q + 3, "Unsprung displacement"),
        ("gear_velocity", "m/s", K.C_QD + 3, "Unsprung velocity"),
        ("gear_acceleration", "m/s²", K.C_QDD + 3, "Unsprung acceleration"),
        ("suspension_travel", "m", K.C_RD, "Suspension travel"),
        ("suspension_velocity", "m/s", K.C_RV, "Suspension velocity"),
        ("suspension_acceleration", "m/s²", K.C_RA, "Suspension acceleration"),
        ("suspension_force", "N", K.C_FS, "Suspension force"),
        ("tyre_force", "N", K.C_FT, "Tyre force"),
        ("active_force", "N", K.C_F, "Actuator force"),
        ("valve_displacement", "m", K.C_L, "Valve displacement"),
        ("flow", "m³/s", K.C_FLOW, "Valve flow"),
        ("vertical_force", "N", K.C_FT, "Vertical ground load"),  # the tyre's force (SPEC §8: V)
    )
    for name, unit, row, label in per_gear:
        for i, gear in enumerate(GEAR_NAMES):
            ch.append(Channel(f"{name}_{gear}", unit, row + i, label=f"{label}, {gear} gear"))
    engineering = (
        ("load_factor", "1", K.C_N, "Load factor"),
        ("wk_acceleration", "m/s²", K.C_AW, "W_k weighted acceleration"),
        ("wk_acceleration_squared", "m²/s⁴", K.C_AW2, "Squared W_k weighted acceleration"),
        ("kinetic_energy", "J", K.C_EKIN, "Kinetic energy"),
        ("potential_energy", "J", K.C_EPOT, "Potential energy"),
        ("spring_energy", "J", K.C_ESPRING, "Energy in springs, stops and tyres"),
        ("dissipated_energy", "J", K.C_EDISS, "Energy dissipated"),
        ("lift_work", "J", K.C_WLIFT, "Energy absorbed by lift"),
        ("actuator_work", "J", K.C_WACT, "Work done by the actuators"),
        ("energy_residual", "J", K.C_ERESID, "Energy balance residual"),
        ("lift", "N", K.C_LIFT, "Lift"),
        ("ground_work", "J", K.C_WGROUND, "Work of the runway on the tyres"),
    )
    for name, unit, row, label in engineering:
        ch.append(Channel(name, unit, row, label=label, engineering=True))
    for name, unit, row, label in (("actuator_power", "W", K.C_POWER, "Hydraulic power"),
                                   ("actuator_energy", "J", K.C_EHYD, "Hydraulic energy"),
                                   ("tyre_compression", "m", K.C_DELTA, "Tyre compression"),
                                   ("drag_force", "N", K.C_DRAG, "Drag ground load (aft)"),
                                   ("wheel_speed", "rad/s", K.C_WHEEL, "Wheel speed"),
                                   ("fore_aft_deflection", "m", K.C_AFT, "Axle fore-aft deflection (aft)"),
                                   ("side_force", "N", K.C_SIDE, "Side ground load (outboard)"),
                                   ("lateral_deflection", "m", K.C_LAT, "Axle lateral deflection (outboard)")):
        for i, gear in enumerate(GEAR_NAMES):
            ch.append(Channel(f"{name}_{gear}", unit, row + i, label=f"{label}, {gear} gear", engineering=True))
    # the paper's tables: nose gear
    ch.append(Channel("suspension_travel", "m", K.C_RD, label="Suspension travel (nose)"))
    ch.append(Channel("suspension_force", "N", K.C_FS, label="Suspension force (nose)"))
    return {c.name: c for c in ch}


CHANNELS: dict[str, Channel] = _build()

#: The measures of the paper's Tables 6–13, plus roll, in this order.
MEASURES = (
    "bounce_displacement", "bounce_momentum", "pitch_displacement", "pitch_momentum",
    "suspension_travel", "suspension_force", "roll_displacement",
)


def channel_scale(name: str, aircraft, mass_factor: float = 1.0) -> float:
    """Factor from channel ``name``'s raw row to its SI value: M (times the mass factor), I_pitch or 1."""
    scale = channel_index(name).scale
    if scale == "sprung_mass":
        return aircraft.sprung_mass * mass_factor
    if scale == "pitch_inertia":
        return aircraft.pitch_inertia
    return 1.0


def channel_index(name: str) -> Channel:
    """The channel called ``name``; a clear KeyError lists the valid names.

    Parameters
    ----------
    name : str
        A channel name, a key of :data:`CHANNELS`.

    Returns
    -------
    Channel
        The channel, its unit and raw row.
    """
    try:
        return CHANNELS[name]
    except KeyError:
        raise KeyError(f"unknown channel {name!r}; channels: {', '.join(CHANNELS)}") from None
