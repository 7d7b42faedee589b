"""Layout of the compiled core's arrays: parameter columns, state rows, workspace rows, lane stride.

``_pack`` fills a design's parameter row by these columns; the kernel modules
(``_rhs``, ``_engineering``, ``_kernel``) read them. Per-gear quantities take
three consecutive columns (nose, left, right). The columns of the parameters that
are packed as they are come from the parameter table
(:func:`activegear.config.parameters.kernel_columns`): a new one is
``kernel_column(name)``.
"""

from __future__ import annotations

from activegear.config.parameters import kernel_columns
from activegear.config.schema import MAX_PIN_POINTS
from activegear.signals.layout import (  # noqa: F401  (the events' rows, shared with the signals)
    N_EXTRA, X_AIRBORNE, X_BOTTOM, X_FMAX, X_PHASE, X_PREV_FS, X_PREV_PD, X_PREV_RD, X_SMAX, X_TOUCHDOWN, X_TOUCHED,
    X_WORK,
)

#: Most designs one thread integrates in lockstep (the SIMD lanes of the loops), and the row
#: stride of every lane array: lane ``j`` of row ``r`` is ``A[r * LANES + j]``. Flat arrays with
#: a stride known to the compiler let it prove the rows apart and vectorize.
LANES = 64

# ---------------------------------------------------------------- parameter columns of a design
class _Layout:
    """Columns handed out one block after another: ``at(width)`` returns the block's first column."""

    def __init__(self):
        self.size = 0

    def at(self, width: int) -> int:
        start, self.size = self.size, self.size + width
        return start


_layout = _Layout()
P_MINV = _layout.at(6)       # 6: inverse of the mass matrix's diagonal
P_B = _layout.at(9)          # 9: the body columns of the kinematic matrix B (its first three), row-major
#: the parameters packed as they are (the parameter table's ``column``s, activegear.config.parameters), in
#: its order: 3 columns (nose, left, right) for a design's or a per-gear parameter, 1 for a scenario's
PARAMETER_COLUMNS = {p.column: _layout.at(p.width) for p in kernel_columns()}


def kernel_column(name: str) -> int:
    """First column of parameter ``name`` (its ``column`` in the parameter table) in a design's row."""
    return PARAMETER_COLUMNS[name]


P_KS = kernel_column("ks")
P_CS = kernel_column("cs")
P_KT = kernel_column("tyre_stiffness")
P_KP = kernel_column("kp")
P_KI = kernel_column("ki")
P_KD = kernel_column("kd")
P_FMAX = kernel_column("force_limit")
P_CT = kernel_column("tyre_damping")
P_STROKE = kernel_column("stroke")       # 3: available stroke (inf: none)
P_GAS_A = kernel_column("piston_area")
P_GAS_P0 = kernel_column("gas_pressure")  # 3: gas pressure at full extension
P_GAS_V0 = kernel_column("gas_volume")    # 3: gas volume at full extension (1 where no gas)
P_GAS_N = kernel_column("polytropic_index")
P_FRICTION = kernel_column("friction")
P_FRICTION_V = kernel_column("friction_velocity")
P_LIFT_T = kernel_column("lift_decay_time")
P_LIFT_END = kernel_column("lift_end")
P_LIFT_START = kernel_column("lift_start")
P_SEAT = kernel_column("seat_x")         # 1: comfort measured this far ahead of the centre of gravity
# the rolling wheels and the gears' fore-aft bending (SPEC §8)
P_WHEELS = kernel_column("wheels")
P_WHEEL_I = kernel_column("wheel_inertia")
P_ROLL_R = kernel_column("rolling_radius")
P_AFT_K = kernel_column("fore_aft_stiffness")
P_AFT_C = kernel_column("fore_aft_damping")
P_AFT_M = kernel_column("fore_aft_mass")
P_FORWARD = kernel_column("forward_speed")
P_MU = kernel_column("tyre_friction")
P_SKID_V = kernel_column("skid_velocity")
P_ROLL_RES = kernel_column("rolling_resistance")
P_BRAKE = kernel_column("brake_torque")   # 1: on each main gear
P_LAT_K = kernel_column("lateral_stiffness")
P_LAT_C = kernel_column("lateral_damping")
P_LAT_M = kernel_column("lateral_mass")
P_CORNER = kernel_column("cornering_stiffness")
P_YAW_I = kernel_column("yaw_inertia")
P_DRIFT = kernel_column("drift_speed")
P_CRAB = kernel_column("crab_angle")      # 1: [deg]
# the model's quantities derived from the parameters
P_C1 = _layout.at(3)
P_C2 = _layout.at(3)
P_LOOP = _layout.at(9)       # 9: B M⁻¹ Bᵀ, row-major
P_LMAX = _layout.at(3)
P_RUNWAY = _layout.at(3)     # 3: a tyre's compression is z_i - runway_i
P_UNILATERAL = _layout.at(1)
P_ACTIVE = _layout.at(1)
P_QC = _layout.at(3)
P_KAPPA = _layout.at(1)
P_EXACT = _layout.at(1)
N_PHI = 144                  # the transition matrix over one sample, 12 x 12, row-major
P_PHI = _layout.at(N_PHI)
# physical model (SPEC §7) and engineering measures
P_PHYSICAL = _layout.at(1)   # 1: the physical touchdown
P_OLEO_ANY = _layout.at(1)   # 1: any oleo-pneumatic strut
P_ROLLING = _layout.at(1)    # 1: the wheels roll (a forward speed, SPEC §8)
P_ARM = _layout.at(1)        # 1: the ground loads' arm below the centre of gravity: its height above the runway [m]
P_GRAVITY = _layout.at(1)    # 1: [m/s²], 0 in the paper's model
P_LIFT = _layout.at(1)       # 1: lift acceleration of the body at λ = 1 [m/s²]
P_KSTOP = _layout.at(3)      # 3: end-stop stiffness
P_OLEO = _layout.at(3)       # 3: 1 for an oleo strut (top-out stop at full extension)
P_TOPOUT = _layout.at(3)     # 3: the top-out stop's deflection at rd = 0 [m]: its preload over its stiffness
P_TOPOUT_K = _layout.at(3)   # 3: the top-out stop's stiffness [N/m]
P_TOPOUT_C = _layout.at(3)   # 3: the top-out stop's damping [N·s/m]
N_PIN = MAX_PIN_POINTS       # points of a metering pin's table
assert N_PIN == 16, "sim/_rhs.py: _pin_area's binary search takes four steps over 16 points"
P_PIN_X = _layout.at(3 * N_PIN)  # 3 x N_PIN: each strut's pin, strokes of its points [m] (gear-major)
P_PIN_A = _layout.at(3 * N_PIN)  # and areas [m²]
P_PIN_D = _layout.at(3 * N_PIN)  # and the PCHIP slopes there [m²/m]
P_PIN_K = _layout.at(3)      # 3: ρ·Ah³/(2·Cd²), the orifice force per ṡ|ṡ| times the area squared; 0: no pin
P_ORIFICE = _layout.at(3)    # 3: orifice force per ṡ|ṡ| in compression
P_REBOUND = _layout.at(3)    # 3: and in rebound
P_DP = _layout.at(3)         # 3: psh - psl of an active gear
P_MASS = _layout.at(6)       # 6: the mass matrix's diagonal
P_ENERGY0 = _layout.at(1)    # 1: kinetic + potential energy at t = 0
P_BOUND = _layout.at(1)      # 1: largest |z|, |z_i| before a landing counts as diverged
N_WK = 8                     # states of the W_k weighting filter
P_WK_A = _layout.at(N_WK * N_WK)  # 64: the filter's discrete transition matrix, row-major
P_WK_B = _layout.at(N_WK)    # 8
P_WK_C = _layout.at(N_WK)    # 8
P_WK_D = _layout.at(1)       # 1
N_PARAM = _layout.size


def layout_text() -> str:
    """The parameter columns as text (``name offset`` per line): the part of the layout the schema decides."""
    return "\n".join(f"{name} {at}" for name, at in PARAMETER_COLUMNS.items()) + f"\nN_PARAM {N_PARAM}\n"


# ---------------------------------------------------------------- state rows of a lane
N_Q = 12       # q (6) and q̇ (6)
Q_DISS = 12    # energy dissipated so far (engineering measures only, like the rows below)
Q_LIFT = 13    # energy absorbed by lift so far
Q_ACT = 14     # work done by the actuators so far
Q_HYD = 15     # 3: hydraulic energy of each actuator so far
N_Y = 18
# the rolling wheels (SPEC §8): integrated, with the rows above, only in a landing with a forward speed
Q_OMEGA = 18   # 3: each gear's wheel speed [rad/s]
Q_AFT = 21     # 3: each axle's fore-aft deflection, positive aft [m]
Q_AFT_V = 24   # 3: and its rate [m/s]
Q_GROUND = 27  # work done on the tyres by the runway's motion relative to the aircraft so far (∫ Σ D·V dt)
Q_SURGE = 28   # the body's forward speed [m/s], from the touchdown's, decelerated by the gears' fore-aft loads
Q_SWAY = 29    # its sideways speed over the runway, positive right [m/s]
Q_YAW = 30     # its heading right of the runway's direction [rad]
Q_YAW_RATE = 31
Q_LAT = 32     # 3: each axle's lateral deflection, positive right [m]
Q_LAT_V = 35   # 3: and its rate [m/s]
N_Y_ROLLING = 38

# ---------------------------------------------------------------- kinematics workspace rows, filled by the kinematics
KIN_RD = 0     # 3: strut travel
KIN_RV = 3     # 3: strut velocity
KIN_FP = 6     # 3: strut force without the actuator
KIN_FT = 9     # 3: tyre force
KIN_U = 12     # 3: PID command without the loop term
KIN_PD = 15    # 1: power dissipated in the struts and tyres
KIN_LIFT = 16  # 1: lift acceleration of the body [m/s²]
# with a forward speed (SPEC §8)
KIN_PITCH = 17  # 1: pitch acceleration of the tyres' drag below the centre of gravity [rad/s²]
KIN_DRAG = 18   # 3: tyre drag, positive aft [N]
KIN_SKID = 21   # 3: skid velocity of the tyre's contact patch [m/s]
KIN_SIDE = 24   # 3: side force across the wheel, positive right [N]
KIN_SLIP = 27   # 3: the contact's velocity across the wheel, positive right [m/s]
KIN_ROLL = 30   # 1: roll acceleration of the ground loads below the centre of gravity [rad/s²]
KIN_YAW = 31    # 1: yaw acceleration [rad/s²]
KIN_ROWS = 32

#: Measure kinds of the early-stopping weights (n, N_KINDS, N_CH): ITAE, peak |x|, RMS, maximum.
N_KINDS = 4
