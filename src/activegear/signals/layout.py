"""Rows of the simulation's output channels: the one layout shared by the kernel and the signal names.

Every kernel row is a plain SI quantity of the three gears or of the six
coordinates; :mod:`activegear.signals.channels` gives them names and units. The
rows from ``C_ENGINEERING`` on are the engineering channels (load factor,
comfort, hydraulic power, energy balance), computed only when the simulator is
asked for engineering measures.
"""

C_Q = 0       # z, theta, phi, z1, z2, z3
C_QD = 6      # their velocities
C_QDD = 12    # their accelerations
C_RD = 18     # suspension travel (nose, left, right)
C_RV = 21     # suspension velocity
C_FS = 24     # suspension force
C_FT = 27     # tyre force
C_RA = 30     # suspension acceleration
C_F = 33      # actuator force (this and the rows below are zero for a passive design)
C_L = 36      # valve displacement
C_FLOW = 39   # valve flow (qc * l: its measures are derived from those of C_L)
C_ENGINEERING = 42
C_N = 42        # load factor at the centre of gravity, 1 - z''/g
C_AW = 43       # ISO 2631-1 W_k weighted vertical acceleration (at the seat)
C_AW2 = 44      # its square (the sum of its squares gives the vibration dose value)
C_POWER = 45    # hydraulic power |Q| (psh - psl) of each actuator
C_EHYD = 48     # hydraulic energy of each actuator so far
C_EKIN = 51     # kinetic energy
C_EPOT = 52     # potential energy (0 at z = 0)
C_ESPRING = 53  # energy stored in the struts, end stops and tyres
C_EDISS = 54    # energy dissipated so far (struts, orifices, friction, tyres)
C_WLIFT = 55    # energy absorbed by lift so far (∫ L ż dt)
C_WACT = 56     # work done by the actuators so far (-∫ f rv dt)
C_ERESID = 57   # energy balance residual: E(0) + ground work - (kin + pot + spring + dissipated + lift - actuators)
C_DELTA = 58    # tyre compression (negative: gap to the runway)
C_LIFT = 61     # lift [N]
C_DRAG = 62     # drag load at each tyre's contact, positive aft [N] (forward speed, SPEC §8; 0 otherwise)
C_WHEEL = 65    # wheel speed of each gear [rad/s]
C_AFT = 68      # fore-aft deflection of each axle, positive aft [m]
C_WGROUND = 71  # work done on the tyres by the runway's motion relative to the aircraft so far (∫ Σ D·V dt)
C_SIDE = 72     # side load at each tyre's contact, positive outboard [N] (forward speed, SPEC §8; 0 otherwise)
C_LAT = 75      # lateral deflection of each axle, positive outboard [m] (forward speed, SPEC §8; 0 otherwise)
N_CH = 78
N_CH_PASSIVE = C_F  # channels accumulated for a passive design
N_CH_ACTIVE = C_FLOW  # channels accumulated for an active design

# Rows of the per-landing events and integrals (engineering measures), written by the kernel
X_TOUCHED = 0    # 1: some tyre has pushed on the runway
X_AIRBORNE = 1   # 1: time with no tyre pushing since the first touchdown [s]
X_TOUCHDOWN = 2  # 3: first time each tyre pushes [s] (inf: never)
X_PHASE = 5      # 3: 0 before touchdown, 1 in the first compression, 2 after its first stroke maximum
X_WORK = 8       # 3: ∫ Fs ds over the first compression
X_FMAX = 11      # 3: largest strut force in the first compression
X_SMAX = 14      # 3: largest stroke in the first compression
X_PREV_FS = 17   # 3: strut force at the previous sample
X_PREV_RD = 20   # 3: stroke at the previous sample
X_BOTTOM = 23    # 3: first time each strut passed its stroke [s] (inf: never)
X_PREV_PD = 26   # 1: dissipated power at the previous sample (exact stepping's trapezoidal rule)
X_STROKE0 = 27   # 3: stroke at each gear's touchdown (the first compression's stroke is counted from it)
X_FIRST = 30     # 1: time of the first touchdown [s] (inf: none yet)
X_AW_SUM = 31    # 1: sum of a_w² over the comfort window
X_AW_N = 32      # 1: samples in the comfort window so far
X_MS = 33        # 1: running mean square of a_w (exponential, time constant MTVV_TIME)
X_MS_MAX = 34    # 1: its largest value (MTVV²)
X_SPUN = 35      # 3: first time each wheel has spun up, its drag through zero from aft [s] (inf: never; forward speed)
X_PREV_DRAG = 38  # 3: drag at the previous sample
N_EXTRA = 41

# Definitions of the measures the kernel accumulates (SI)
#: the first compression ends when, having used STROKE_MIN [m] past its stroke at touchdown, the stroke falls
#: STROKE_DROP [m] below its running maximum, or STROKE_DROP_FRACTION of the stroke used if that is more: a
#: jitter on the top-out stop (a preload over its stiffness: a few mm) or a ripple is no maximum
STROKE_MIN = 5e-3
STROKE_DROP = 1e-3
STROKE_DROP_FRACTION = 0.02
#: a_w is the RMS of the weighted acceleration over this long from the first touchdown [s]
AW_WINDOW = 4.0
#: integration time of the running RMS whose maximum is the MTVV (ISO 2631-1 §6.3.1: 1 s) [s]
MTVV_TIME = 1.0

