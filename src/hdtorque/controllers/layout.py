"""Index layout of the flat arrays a controller program hands to its kernel.

A program is ``(kind, filter bank, ints, floats, state, work)``. Kernels index
these arrays with the constants below; Python code builds them with
:func:`hdtorque.controllers.program.build_program`. Keeping every offset in
one module keeps the Python side and the compiled side in step.
"""

__all__ = [
    "KIND_NAMES", "KIND_IMC", "KIND_DOB_RLC", "KIND_DOB_RLC_MEMORY", "KIND_RLC_ERROR",
    "KIND_DOB_FEEDBACK", "KIND_DOB_AFC", "KIND_DOB_RLC_PC",
    "F_K", "F_MODEL", "F_QU", "F_QY",
    "I_KIND", "I_NORD", "I_NSPEED", "I_NGRID", "I_LEAD", "I_NMAP", "I_SCHED", "N_INTS",
    "P_DT", "P_GAIN", "P_WMAX", "P_MAP_LO", "P_MAP_HI", "P_LEAK", "P_SCHED_FORGET",
    "P_SCHED_RIDGE", "P_SCHED_SPEED", "P_SCHED_TORQUE", "P_SPEED_ALPHA", "N_FIXED_FLOATS",
    "S_ENTRY", "S_ENTRY_VALID", "S_CELL", "S_QPREV", "S_ACC_LEN", "S_NSAMP", "S_NUPD",
    "S_INIT", "S_LAST_SPEED", "S_PREV_SPEED", "S_MAP_SIGN", "S_SPEED_EST", "S_ACC_V",
    "S_ACC_R", "S_ANCHOR_V", "S_ANCHOR_X", "S_SCHED_HAVE", "S_PREV_ZV", "S_PREV_X",
    "S_R11", "S_R12", "S_R22", "S_SCHED_SIGN", "N_FIXED_STATES",
    "W_UFB", "W_YM", "W_E", "W_UFF", "W_DHAT", "W_U", "W_EVENT", "N_WORK",
]

# controller kinds (the CLI names are in KIND_NAMES)
KIND_IMC = 0
KIND_DOB_RLC = 1
KIND_DOB_RLC_MEMORY = 2
KIND_RLC_ERROR = 3
KIND_DOB_FEEDBACK = 4
KIND_DOB_AFC = 5
KIND_DOB_RLC_PC = 6
KIND_NAMES = {
    "imc": KIND_IMC,
    "dob-rlc": KIND_DOB_RLC,
    "dob-rlc-memory": KIND_DOB_RLC_MEMORY,
    "rlc-error": KIND_RLC_ERROR,
    "dob-feedback": KIND_DOB_FEEDBACK,
    "dob-afc": KIND_DOB_AFC,
    "dob-rlc-pc": KIND_DOB_RLC_PC,
}

# filters of the bank
F_K = 0       # IMC controller Q_im P_n^-1, eq. (4) and Fig. 2
F_MODEL = 1   # internal model P_n, eq. (1)
F_QU = 2      # Q_do acting on the command, eq. (6)
F_QY = 3      # Q_do P_n^-1 acting on the measured torque, eq. (6)

# ints
I_KIND = 0     # controller kind
I_NORD = 1     # number of learned orders (Fourier forms)
I_NSPEED = 2   # points of the speed grid of the learning gain table
I_NGRID = 3    # cells of the memory table over one revolution
I_LEAD = 4     # phase lead of the error-based repetitive controller, cells
I_NMAP = 5     # speed bins of the learned-weight map (0: no map)
I_SCHED = 6    # 1: weights scheduled on speed and torque (schedule_kernel)
N_INTS = 8

# fixed floats; variable-length blocks follow (see program.py)
P_DT = 0       # sample period, s
P_GAIN = 1     # learning gain (rlc-error, dob-afc), dimensionless or 1/s
P_WMAX = 2     # bound of each learned component (cos/sin pair magnitude, table cell), Nm
P_MAP_LO = 3   # lowest speed of the map, rad/s (motor)
P_MAP_HI = 4   # highest speed of the map, rad/s (motor)
P_LEAK = 5     # leakage per update (0: none)
P_SCHED_FORGET = 6  # schedule: forgetting factor of the slopes' least squares, per revolution
P_SCHED_RIDGE = 7   # schedule: ridge of the slopes' least squares (feature units squared)
P_SCHED_SPEED = 8   # schedule: speed feature scale, rad/s (0: no speed feature)
P_SCHED_TORQUE = 9  # schedule: torque feature scale, Nm (0: no torque feature)
P_SPEED_ALPHA = 10  # smoothing factor of the speed estimate per sample, min(dt/tau, 1)
N_FIXED_FLOATS = 12

# fixed states; learned weights, accumulators and tables follow
S_ENTRY = 0        # revolution boundary (units of 2 pi) through which the current one was entered
S_ENTRY_VALID = 1  # 1 when S_ENTRY is known
S_CELL = 2         # floor(q_m / 2 pi) at the previous sample
S_QPREV = 3        # q_m at the previous sample, rad
S_ACC_LEN = 4      # angle travelled in the current revolution, rad
S_NSAMP = 5        # samples in the current revolution
S_NUPD = 6         # number of learning updates so far
S_INIT = 7         # 1 after the first sample
S_LAST_SPEED = 8   # mean speed of the last complete revolution, rad/s
S_PREV_SPEED = 9   # mean speed of the revolution before, rad/s
S_MAP_SIGN = 10    # direction of rotation the speed map was learned in (0: empty)
S_SPEED_EST = 11   # low-passed motor speed, rad/s
S_ACC_V = 12       # integral of |speed estimate| |dq| over the current revolution
S_ACC_R = 13       # integral of r |dq| over the current revolution, Nm rad
S_ANCHOR_V = 14    # schedule: speed feature the live weights hold for
S_ANCHOR_X = 15    # schedule: torque feature the live weights hold for
S_SCHED_HAVE = 16  # schedule: 1 once a revolution's target is stored
S_PREV_ZV = 17     # schedule: speed feature of the last revolution
S_PREV_X = 18      # schedule: torque feature of the last revolution
S_R11 = 19         # schedule: information matrix of the features' changes (3 entries)
S_R12 = 20
S_R22 = 21
S_SCHED_SIGN = 22  # schedule: direction of rotation the slopes were learned in
N_FIXED_STATES = 24

# work (per-sample intermediate values, readable after each step)
W_UFB = 0    # IMC feedback command u_fb, Nm
W_YM = 1     # internal-model output, Nm
W_E = 2      # IMC feedback signal r - (y - y_model), Nm
W_UFF = 3    # learned feedforward u_ff, Nm
W_DHAT = 4   # DOB estimate of the compensation error, eq. (6), Nm
W_U = 5      # total command, Nm
W_EVENT = 6  # 1 when this sample completed a revolution and updated the learning
N_WORK = 8
