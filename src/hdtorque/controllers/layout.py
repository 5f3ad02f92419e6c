# ruff: noqa: E501
"""Index constants and block offsets of controller programs (GENERATED, do not edit).

Generated from :mod:`hdtorque.controllers.schema` by
``python -m hdtorque.controllers.schema``; ``tests/controllers/test_schema.py``
fails when this file and the schema disagree. The constants are plain ints
(numba folds them); ``off_<block>(ints)`` and ``len_<block>(ints)`` give each
variable block's start and length, from compiled kernels and Python alike.
"""

import numba as nb

__all__ = [
    "F_K",
    "F_MODEL",
    "F_QU",
    "F_QY",
    "N_FILTERS",
    "I_KIND",
    "I_NORD",
    "I_NSPEED",
    "I_NGRID",
    "I_LEAD",
    "I_NMAP",
    "I_SCHED",
    "I_DOB",
    "I_SIGNAL",
    "I_STORE",
    "I_CONTINUOUS",
    "I_NSUP",
    "I_NX",
    "I_ONLINE",
    "I_NEST",
    "I_DIRW",
    "I_NREV",
    "I_NRORD",
    "N_INTS",
    "P_DT",
    "P_GAIN",
    "P_WMAX",
    "P_MAP_LO",
    "P_MAP_HI",
    "P_LEAK",
    "P_SCHED_FORGET",
    "P_SCHED_RIDGE",
    "P_SCHED_SPEED",
    "P_SCHED_TORQUE",
    "P_SPEED_ALPHA",
    "P_MAX_U",
    "P_MAX_Y",
    "P_MAX_DQ",
    "P_FAULT_N",
    "P_STUCK_N",
    "P_STUCK_DU",
    "P_RAMP_STEP",
    "P_REHOME_N",
    "P_SUP_REVS",
    "P_SUP_GROWTH",
    "P_SUP_FLOOR",
    "P_EST_FORGET",
    "P_EST_P0",
    "P_EST_CONF",
    "P_EST_MIN_DW",
    "P_EST_LO",
    "P_EST_HI",
    "P_EST_PHASE",
    "P_EST_DITHER",
    "P_EST_DSPEED",
    "P_SUP_JUMP",
    "P_RAMP_IN_STEP",
    "P_SETTLE_N",
    "P_SUP_FAR",
    "N_FIXED_FLOATS",
    "S_ENTRY",
    "S_ENTRY_VALID",
    "S_CELL",
    "S_QPREV",
    "S_ACC_LEN",
    "S_NSAMP",
    "S_NUPD",
    "S_INIT",
    "S_LAST_SPEED",
    "S_PREV_SPEED",
    "S_MAP_SIGN",
    "S_SPEED_EST",
    "S_ACC_V",
    "S_ACC_R",
    "S_ANCHOR_V",
    "S_ANCHOR_X",
    "S_SCHED_HAVE",
    "S_PREV_ZV",
    "S_PREV_X",
    "S_R11",
    "S_R12",
    "S_R22",
    "S_SCHED_SIGN",
    "S_HAVE_VALID",
    "S_VALID_R",
    "S_VALID_Y",
    "S_VALID_Q",
    "S_GAP",
    "S_FAULT",
    "S_RAMP",
    "S_Y_RAW",
    "S_STUCK_N",
    "S_STUCK_ULO",
    "S_STUCK_UHI",
    "S_Q_RAW",
    "S_REHOME_N",
    "S_SETTLE",
    "S_INVALID",
    "S_LIMITED",
    "S_N_INVALID",
    "S_N_FAULTS",
    "S_N_LIMITED",
    "S_N_TRIPS",
    "S_N_REHOMED",
    "S_N_EVENTS",
    "S_EST_HAVE",
    "S_EST_SPEED",
    "S_HOLD_D",
    "S_VALID_DQ",
    "S_MAP_SPEED",
    "S_MAP_JUMP",
    "S_TABLE_DIR",
    "S_TABLE_TURN",
    "S_TABLE_SETTLE",
    "S_TABLE_BLEND",
    "S_HALF_N",
    "S_SUP_REF",
    "S_SUP_REF_SPEED",
    "S_STEADY_SPEED",
    "N_FIXED_STATES",
    "W_UFB",
    "W_YM",
    "W_E",
    "W_UFF",
    "W_DHAT",
    "W_U",
    "W_EVENT",
    "W_URAW",
    "W_VALID",
    "W_R",
    "W_Y",
    "W_Q",
    "W_UIN",
    "N_WORK",
    "off_orders",
    "len_orders",
    "off_gain_speeds",
    "len_gain_speeds",
    "off_gain_re",
    "len_gain_re",
    "off_gain_im",
    "len_gain_im",
    "off_alpha",
    "len_alpha",
    "off_est_prior",
    "len_est_prior",
    "off_bank_dc",
    "len_bank_dc",
    "off_rev_speeds",
    "len_rev_speeds",
    "off_rev_model",
    "len_rev_model",
    "floats_size",
    "off_weights",
    "len_weights",
    "off_weight_acc",
    "len_weight_acc",
    "off_weights_other",
    "len_weights_other",
    "off_weights_steady",
    "len_weights_steady",
    "off_weights_mean_acc",
    "len_weights_mean_acc",
    "off_table",
    "len_table",
    "off_table_signal",
    "len_table_signal",
    "off_table_angle",
    "len_table_angle",
    "off_table_scratch",
    "len_table_scratch",
    "off_table_other",
    "len_table_other",
    "off_table_steady",
    "len_table_steady",
    "off_map_weights",
    "len_map_weights",
    "off_map_flags",
    "len_map_flags",
    "off_sched_speed_slopes",
    "len_sched_speed_slopes",
    "off_sched_torque_slopes",
    "len_sched_torque_slopes",
    "off_sched_targets",
    "len_sched_targets",
    "off_sched_speed_cross",
    "len_sched_speed_cross",
    "off_sched_torque_cross",
    "len_sched_torque_cross",
    "off_est_gain",
    "len_est_gain",
    "off_est_cov",
    "len_est_cov",
    "off_est_conf",
    "len_est_conf",
    "off_est_prev",
    "len_est_prev",
    "off_sup_prev",
    "len_sup_prev",
    "off_sup_count",
    "len_sup_count",
    "off_sup_gain",
    "len_sup_gain",
    "off_sup_events",
    "len_sup_events",
    "state_size",
]

# bank
#: IMC controller Q_im P_n^-1, eq. (4) and Fig. 2
F_K = 0
#: internal model P_n, eq. (1)
F_MODEL = 1
#: Q_do acting on the command, eq. (6)
F_QU = 2
#: Q_do P_n^-1 acting on the measured torque, eq. (6)
F_QY = 3
#: length of the fixed part of bank
N_FILTERS = 4

# ints
#: index of the controller kind in the registry
I_KIND = 0
#: number M of learned orders (Fourier store)
I_NORD = 1
#: points of the speed grid of the learning-gain table
I_NSPEED = 2
#: cells N of the angle table over one revolution (table store)
I_NGRID = 3
#: phase lead of the table update along the rotation, cells
I_LEAD = 4
#: speed bins B of the learned-weight map (0: no map)
I_NMAP = 5
#: 1: Fourier weights scheduled on speed and torque (schedule_kernel)
I_SCHED = 6
#: 0: no DOB; 1: DOB estimate d_hat beside the IMC loop, eq. (6); 2: DOB inside the real-time loop
I_DOB = 7
#: what is learned from: 0 nothing, 1 d_hat, 2 the tracking error r - y
I_SIGNAL = 8
#: 0: nothing learned; 1: Fourier weights; 2: angle table
I_STORE = 9
#: 1: Fourier weights adapted every sample instead of once per revolution
I_CONTINUOUS = 10
#: learned units the supervisor watches: NORD (Fourier), 1 (table), 0 (none)
I_NSUP = 11
#: state length of each filter of the bank (its padded order)
I_NX = 12
#: 1: the learning-loop gain per order is estimated online (gain_est_kernel)
I_ONLINE = 13
#: speed bins of the online loop-gain estimate (NMAP, at least 1; 0: off)
I_NEST = 14
#: 1: Fourier weights kept per direction of rotation (weights_other, weights_steady; the kinds whose map and schedule follow the signed speed, and with CONTINUOUS their mean over a revolution)
I_DIRW = 15
#: speed points of the reversal model (0: none, the other direction's store starts as this one's mirror)
I_NREV = 16
#: orders of the reversal model: the learned orders (Fourier), orders 1..NRORD (table)
I_NRORD = 17
#: length of the fixed part of ints
N_INTS = 20

# floats
#: sample period, s
P_DT = 0
#: learning gain (table update: dimensionless; continuous Fourier: 1/s)
P_GAIN = 1
#: bound of each learned component (cos/sin pair magnitude, table cell), Nm
P_WMAX = 2
#: lowest speed of the map, rad/s (motor)
P_MAP_LO = 3
#: highest speed of the map, rad/s (motor)
P_MAP_HI = 4
#: leakage per update (0: none)
P_LEAK = 5
#: schedule: forgetting factor of the slopes' least squares, per revolution
P_SCHED_FORGET = 6
#: schedule: ridge of the slopes' least squares (feature units squared)
P_SCHED_RIDGE = 7
#: schedule: speed feature scale, rad/s (0: no speed feature)
P_SCHED_SPEED = 8
#: schedule: torque feature scale, Nm (0: no torque feature)
P_SCHED_TORQUE = 9
#: smoothing factor of the speed estimate per sample, min(dt/tau, 1)
P_SPEED_ALPHA = 10
#: guard: command limit max_command_nm, Nm
P_MAX_U = 11
#: guard: largest valid |y| (max_measurement_nm), Nm; |r| is clipped to it
P_MAX_Y = 12
#: guard: largest possible q_m step per sample, max_speed x dt x 2 pi x 1.5, rad
P_MAX_DQ = 13
#: guard: consecutive invalid samples that make a fault (fault_ms / dt)
P_FAULT_N = 14
#: guard: samples of a bit-identical y (while the command changes) that are invalid (stuck_ms / dt)
P_STUCK_N = 15
#: guard: command change that counts as changing, Nm
P_STUCK_DU = 16
#: guard: command-scale change per sample of the fault ramp (dt / 10 ms)
P_RAMP_STEP = 17
#: guard: samples of a self-consistent offset q_m before it is taken as the new angle
P_REHOME_N = 18
#: supervisor: consecutive bad revolutions that trip an order (0: off)
P_SUP_REVS = 19
#: supervisor: relative growth per revolution of an error that counts
P_SUP_GROWTH = 20
#: supervisor: error below which no growth counts, Nm
P_SUP_FLOOR = 21
#: online gain: forgetting factor of the RLS per informative revolution
P_EST_FORGET = 22
#: online gain: prior covariance of the loop-gain estimate, 1/Nm^2
P_EST_P0 = 23
#: online gain: covariance (fraction of EST_P0) below which it is confident
P_EST_CONF = 24
#: online gain: smallest weight change per revolution that is excitation, Nm
P_EST_MIN_DW = 25
#: online gain: lowest |estimate| / |prior|
P_EST_LO = 26
#: online gain: highest |estimate| / |prior|
P_EST_HI = 27
#: online gain: largest change of the estimate's phase per revolution, rad
P_EST_PHASE = 28
#: online gain: probing kick added to a converged order's weights, Nm (0: off)
P_EST_DITHER = 29
#: online gain: largest relative speed change between two revolutions it pairs
P_EST_DSPEED = 30
#: supervisor: growth factor in one revolution that trips at once (0: off)
P_SUP_JUMP = 31
#: guard: phase change per sample of the resume's raised-cosine ramp (K's input and the learned feedforward) after a fault (dt / ramp time)
P_RAMP_IN_STEP = 32
#: guard: samples after the resume's ramp before the learning trusts the filters again
P_SETTLE_N = 33
#: supervisor: an error above this many times S_SUP_REF that grew trips at once (0: off)
P_SUP_FAR = 34
#: length of the fixed part of floats
N_FIXED_FLOATS = 40

# state
#: revolution boundary (units of 2 pi) through which the current one was entered
S_ENTRY = 0
#: 1 when S_ENTRY is known
S_ENTRY_VALID = 1
#: floor(q_m / 2 pi) at the previous sample
S_CELL = 2
#: q_m at the previous sample, rad
S_QPREV = 3
#: angle travelled in the current revolution, rad
S_ACC_LEN = 4
#: samples in the current revolution
S_NSAMP = 5
#: number of learning updates so far
S_NUPD = 6
#: 1 after the first sample
S_INIT = 7
#: mean speed of the last complete revolution, rad/s
S_LAST_SPEED = 8
#: mean speed of the revolution before, rad/s
S_PREV_SPEED = 9
#: direction of rotation the speed map was learned in (0: empty)
S_MAP_SIGN = 10
#: low-passed motor speed, rad/s
S_SPEED_EST = 11
#: integral of |speed estimate| |dq| over the current revolution
S_ACC_V = 12
#: integral of r |dq| over the current revolution, Nm rad
S_ACC_R = 13
#: schedule: speed feature the live weights hold for
S_ANCHOR_V = 14
#: schedule: torque feature the live weights hold for
S_ANCHOR_X = 15
#: schedule: 1 once a revolution's target is stored
S_SCHED_HAVE = 16
#: schedule: speed feature of the last revolution
S_PREV_ZV = 17
#: schedule: torque feature of the last revolution
S_PREV_X = 18
#: schedule: information matrix of the features' changes, (1, 1)
S_R11 = 19
#: schedule: information matrix, (1, 2)
S_R12 = 20
#: schedule: information matrix, (2, 2)
S_R22 = 21
#: schedule: direction of rotation the slopes were learned in
S_SCHED_SIGN = 22
#: guard: 1 once a valid sample was seen
S_HAVE_VALID = 23
#: guard: r of the last valid sample, Nm
S_VALID_R = 24
#: guard: y of the last valid sample, Nm
S_VALID_Y = 25
#: guard: q_m of the last valid sample, rad
S_VALID_Q = 26
#: guard: consecutive invalid samples
S_GAP = 27
#: guard: 1 while in fault (command ramped to zero, learning frozen)
S_FAULT = 28
#: guard: scale of the command in [0, 1] in a fault; the phase in [0, 1] of the resume's raised cosine after it (1 outside a fault and its ramps)
S_RAMP = 29
#: guard: y of the previous sample as received
S_Y_RAW = 30
#: guard: consecutive samples with a bit-identical y
S_STUCK_N = 31
#: guard: lowest command since y got stuck, Nm
S_STUCK_ULO = 32
#: guard: highest command since y got stuck, Nm
S_STUCK_UHI = 33
#: guard: q_m of the previous sample as received
S_Q_RAW = 34
#: guard: consecutive samples of a self-consistent offset q_m
S_REHOME_N = 35
#: guard: valid samples left before the learning trusts the filters again
S_SETTLE = 36
#: status: 1 when the last sample was invalid
S_INVALID = 37
#: status: 1 when the last command was limited
S_LIMITED = 38
#: status: invalid samples so far
S_N_INVALID = 39
#: status: fault entries so far
S_N_FAULTS = 40
#: status: limited commands so far
S_N_LIMITED = 41
#: status: supervisor trips so far
S_N_TRIPS = 42
#: status: re-anchorings of the motor angle so far
S_N_REHOMED = 43
#: supervisor: events recorded in sup_events
S_N_EVENTS = 44
#: online gain: 1 when est_prev holds the last revolution's theta and weights
S_EST_HAVE = 45
#: online gain: mean speed of that revolution, rad/s
S_EST_SPEED = 46
#: guard: disturbance estimate y - y_model of the last valid sample, Nm
S_HOLD_D = 47
#: guard: q_m change per sample at the last valid sample, rad (invalid samples use the angle predicted from it)
S_VALID_DQ = 48
#: speed map: |motor speed| the live weights hold for, rad/s (the last revolution's, or where the map was last read)
S_MAP_SPEED = 49
#: speed map: 1 when the speed left the live weights' bin in this revolution (a jump: nothing stored), 2 when the weights were then read from the map (nothing updated, the schedule's slopes held)
S_MAP_JUMP = 50
#: table store (and DIRW weights): direction of rotation the table (the weights) holds, +-1 (table_other, weights_other not learned yet) or +-2 (learned in the other direction); 0: none yet
S_TABLE_DIR = 51
#: table store (and DIRW weights): motor angle travelled back against that direction from the furthest point reached, rad (one table cell, for weights DIRW_TURN_RAD: a change of direction)
S_TABLE_TURN = 52
#: table store (and DIRW weights): 1 after a change of direction until a revolution at a steady speed: the revolutions before it are not learned
S_TABLE_SETTLE = 53
#: table store: phase left, in [0, 1], of the raised-cosine blend from table_other to table after a change of direction (0: none)
S_TABLE_BLEND = 54
#: samples of the current revolution when it had travelled half a revolution (0: not yet)
S_HALF_N = 55
#: supervisor: rms over its units of the first learning update's errors at this speed, Nm (the disturbance before anything was learned; 0: not yet)
S_SUP_REF = 56
#: supervisor: |mean speed| of the revolution S_SUP_REF was taken at, rad/s (the reference is taken again when the speed leaves it by more than SUP_REF_DSPEED)
S_SUP_REF_SPEED = 57
#: table store (and DIRW weights): |mean speed| of the last revolution kept as its direction's (table_steady, weights_steady), rad/s
S_STEADY_SPEED = 58
#: length of the fixed part of state
N_FIXED_STATES = 64

# work
#: IMC feedback command u_fb, Nm
W_UFB = 0
#: internal-model output, Nm
W_YM = 1
#: IMC feedback signal r - (y - y_model), Nm
W_E = 2
#: learned feedforward u_ff, Nm
W_UFF = 3
#: DOB estimate of the compensation error, eq. (6), Nm
W_DHAT = 4
#: total command, Nm
W_U = 5
#: 1 when this sample completed a revolution and updated the learning
W_EVENT = 6
#: command before the limit and the fault ramp (divergence shows here), Nm
W_URAW = 7
#: guard: 1 when this sample is valid
W_VALID = 8
#: guard: the r the controller used (the last valid one on an invalid sample), Nm
W_R = 9
#: guard: the y the controller used, Nm
W_Y = 10
#: guard: the q_m the controller used, rad
W_Q = 11
#: IMC feedback part of the applied command: drives the internal model and the DOB (u_fb unless limited or ramped), Nm
W_UIN = 12
#: length of the fixed part of work
N_WORK = 16


@nb.njit(cache=True, inline="always")
def off_orders(pi):
    """Start of orders in floats: learned orders m, cycles/rev."""
    return N_FIXED_FLOATS


@nb.njit(cache=True, inline="always")
def len_orders(pi):
    """Length of orders in floats (NORD)."""
    return pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_gain_speeds(pi):
    """Start of gain_speeds in floats: |motor speed| grid of the gain table, rad/s."""
    return N_FIXED_FLOATS + pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_gain_speeds(pi):
    """Length of gain_speeds in floats (NSPEED)."""
    return pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def off_gain_re(pi):
    """Start of gain_re in floats: real part of the gain per (speed, order)."""
    return N_FIXED_FLOATS + pi[I_NORD] + pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def len_gain_re(pi):
    """Length of gain_re in floats (NSPEED*NORD)."""
    return pi[I_NORD] * pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def off_gain_im(pi):
    """Start of gain_im in floats: imaginary part of the gain per (speed, order)."""
    return N_FIXED_FLOATS + pi[I_NORD] + pi[I_NSPEED] + pi[I_NORD] * pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def len_gain_im(pi):
    """Length of gain_im in floats (NSPEED*NORD)."""
    return pi[I_NORD] * pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def off_alpha(pi):
    """Start of alpha in floats: circular convolution kernel of the table's alpha."""
    return N_FIXED_FLOATS + pi[I_NORD] + pi[I_NSPEED] + 2 * pi[I_NORD] * pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def len_alpha(pi):
    """Length of alpha in floats (NGRID)."""
    return pi[I_NGRID]


@nb.njit(cache=True, inline="always")
def off_est_prior(pi):
    """Start of est_prior in floats: online gain: prior (nominal) learning-loop gain K G_n per (bin, order), re/im."""
    return N_FIXED_FLOATS + pi[I_NGRID] + pi[I_NORD] + pi[I_NSPEED] + 2 * pi[I_NORD] * pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def len_est_prior(pi):
    """Length of est_prior in floats (NEST*2*NORD)."""
    return 2 * pi[I_NEST] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_bank_dc(pi):
    """Start of bank_dc in floats: DC steady state per unit input of each bank filter, (I - A)^-1 B."""
    return N_FIXED_FLOATS + pi[I_NGRID] + pi[I_NORD] + pi[I_NSPEED] + 2 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NORD] * pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def len_bank_dc(pi):
    """Length of bank_dc in floats (4*NX)."""
    return 4 * pi[I_NX]


@nb.njit(cache=True, inline="always")
def off_rev_speeds(pi):
    """Start of rev_speeds in floats: |motor speed| grid of the reversal model, rad/s."""
    return N_FIXED_FLOATS + pi[I_NGRID] + pi[I_NORD] + pi[I_NSPEED] + 4 * pi[I_NX] + 2 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NORD] * pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def len_rev_speeds(pi):
    """Length of rev_speeds in floats (NREV)."""
    return pi[I_NREV]


@nb.njit(cache=True, inline="always")
def off_rev_model(pi):
    """Start of rev_model in floats: reversal model per (speed, order): a0, a1, b0, b1 (re, im), the other direction's store is (a0 + tau a1) / (b0 + tau b1) times a positive direction's."""
    return N_FIXED_FLOATS + pi[I_NGRID] + pi[I_NORD] + pi[I_NREV] + pi[I_NSPEED] + 4 * pi[I_NX] + 2 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NORD] * pi[I_NSPEED]


@nb.njit(cache=True, inline="always")
def len_rev_model(pi):
    """Length of rev_model in floats (8*NREV*NRORD)."""
    return 8 * pi[I_NREV] * pi[I_NRORD]


@nb.njit(cache=True, inline="always")
def floats_size(pi):
    """Length of the floats array of a program with these ints."""
    return N_FIXED_FLOATS + pi[I_NGRID] + pi[I_NORD] + pi[I_NREV] + pi[I_NSPEED] + 4 * pi[I_NX] + 2 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NORD] * pi[I_NSPEED] + 8 * pi[I_NREV] * pi[I_NRORD]


@nb.njit(cache=True, inline="always")
def off_weights(pi):
    """Start of weights in state: learned cos/sin weights per order, Nm."""
    return N_FIXED_STATES


@nb.njit(cache=True, inline="always")
def len_weights(pi):
    """Length of weights in state (2*NORD)."""
    return 2 * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_weight_acc(pi):
    """Start of weight_acc in state: their accumulators over the revolution, eq. (12)."""
    return N_FIXED_STATES + 2 * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_weight_acc(pi):
    """Length of weight_acc in state (2*NORD)."""
    return 2 * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_weights_other(pi):
    """Start of weights_other in state: the weights of the other direction of rotation, Nm."""
    return N_FIXED_STATES + 4 * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_weights_other(pi):
    """Length of weights_other in state (DIRW*2*NORD)."""
    return 2 * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_weights_steady(pi):
    """Start of weights_steady in state: the weights after their last revolution at a steady speed (kept as this direction's on a reversal), Nm."""
    return N_FIXED_STATES + 4 * pi[I_NORD] + 2 * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_weights_steady(pi):
    """Length of weights_steady in state (DIRW*2*NORD)."""
    return 2 * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_weights_mean_acc(pi):
    """Start of weights_mean_acc in state: weights adapted every sample: their integral over the revolution's angle, Nm rad."""
    return N_FIXED_STATES + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_weights_mean_acc(pi):
    """Length of weights_mean_acc in state (DIRW*CONTINUOUS*2*NORD)."""
    return 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_table(pi):
    """Start of table in state: angle table of the learned feedforward, Nm."""
    return N_FIXED_STATES + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_table(pi):
    """Length of table in state (NGRID)."""
    return pi[I_NGRID]


@nb.njit(cache=True, inline="always")
def off_table_signal(pi):
    """Start of table_signal in state: accumulated signal |dq| per cell."""
    return N_FIXED_STATES + pi[I_NGRID] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_table_signal(pi):
    """Length of table_signal in state (NGRID)."""
    return pi[I_NGRID]


@nb.njit(cache=True, inline="always")
def off_table_angle(pi):
    """Start of table_angle in state: accumulated angle |dq| per cell, rad."""
    return N_FIXED_STATES + 2 * pi[I_NGRID] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_table_angle(pi):
    """Length of table_angle in state (NGRID)."""
    return pi[I_NGRID]


@nb.njit(cache=True, inline="always")
def off_table_scratch(pi):
    """Start of table_scratch in state: scratch row of the alpha convolution."""
    return N_FIXED_STATES + 3 * pi[I_NGRID] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_table_scratch(pi):
    """Length of table_scratch in state (NGRID)."""
    return pi[I_NGRID]


@nb.njit(cache=True, inline="always")
def off_table_other(pi):
    """Start of table_other in state: the angle table of the other direction of rotation, Nm."""
    return N_FIXED_STATES + 4 * pi[I_NGRID] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_table_other(pi):
    """Length of table_other in state (NGRID)."""
    return pi[I_NGRID]


@nb.njit(cache=True, inline="always")
def off_table_steady(pi):
    """Start of table_steady in state: the table after its last revolution at a steady speed (kept as this direction's on a reversal), Nm."""
    return N_FIXED_STATES + 5 * pi[I_NGRID] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_table_steady(pi):
    """Length of table_steady in state (NGRID)."""
    return pi[I_NGRID]


@nb.njit(cache=True, inline="always")
def off_map_weights(pi):
    """Start of map_weights in state: speed map: 2M weights per bin."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_map_weights(pi):
    """Length of map_weights in state (NMAP*2*NORD)."""
    return 2 * pi[I_NMAP] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_map_flags(pi):
    """Start of map_flags in state: speed map: 1 where a bin holds weights."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_map_flags(pi):
    """Length of map_flags in state (NMAP)."""
    return pi[I_NMAP]


@nb.njit(cache=True, inline="always")
def off_sched_speed_slopes(pi):
    """Start of sched_speed_slopes in state: schedule: speed slopes b_v."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sched_speed_slopes(pi):
    """Length of sched_speed_slopes in state (SCHED*2*NORD)."""
    return 2 * pi[I_NORD] * pi[I_SCHED]


@nb.njit(cache=True, inline="always")
def off_sched_torque_slopes(pi):
    """Start of sched_torque_slopes in state: schedule: torque slopes b_x."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 2 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sched_torque_slopes(pi):
    """Length of sched_torque_slopes in state (SCHED*2*NORD)."""
    return 2 * pi[I_NORD] * pi[I_SCHED]


@nb.njit(cache=True, inline="always")
def off_sched_targets(pi):
    """Start of sched_targets in state: schedule: last revolution's target."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 4 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sched_targets(pi):
    """Length of sched_targets in state (SCHED*2*NORD)."""
    return 2 * pi[I_NORD] * pi[I_SCHED]


@nb.njit(cache=True, inline="always")
def off_sched_speed_cross(pi):
    """Start of sched_speed_cross in state: schedule: cross terms of b_v's LSQ."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 6 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sched_speed_cross(pi):
    """Length of sched_speed_cross in state (SCHED*2*NORD)."""
    return 2 * pi[I_NORD] * pi[I_SCHED]


@nb.njit(cache=True, inline="always")
def off_sched_torque_cross(pi):
    """Start of sched_torque_cross in state: schedule: cross terms of b_x's LSQ."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 8 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sched_torque_cross(pi):
    """Length of sched_torque_cross in state (SCHED*2*NORD)."""
    return 2 * pi[I_NORD] * pi[I_SCHED]


@nb.njit(cache=True, inline="always")
def off_est_gain(pi):
    """Start of est_gain in state: online gain: estimated learning-loop gain K G per (bin, order), re/im."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_est_gain(pi):
    """Length of est_gain in state (NEST*2*NORD)."""
    return 2 * pi[I_NEST] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_est_cov(pi):
    """Start of est_cov in state: online gain: RLS covariance per (bin, order), 1/Nm^2."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 2 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_est_cov(pi):
    """Length of est_cov in state (NEST*NORD)."""
    return pi[I_NEST] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_est_conf(pi):
    """Start of est_conf in state: online gain: 1 once confident (latched), per (bin, order)."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 3 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_est_conf(pi):
    """Length of est_conf in state (NEST*NORD)."""
    return pi[I_NEST] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def off_est_prev(pi):
    """Start of est_prev in state: online gain: last revolution's theta and applied weights per order, re/im."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 4 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_est_prev(pi):
    """Length of est_prev in state (ONLINE*4*NORD)."""
    return 4 * pi[I_NORD] * pi[I_ONLINE]


@nb.njit(cache=True, inline="always")
def off_sup_prev(pi):
    """Start of sup_prev in state: supervisor: compensation error of the last revolution."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 4 * pi[I_DIRW] * pi[I_NORD] + 4 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 4 * pi[I_NORD] * pi[I_ONLINE] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sup_prev(pi):
    """Length of sup_prev in state (NSUP)."""
    return pi[I_NSUP]


@nb.njit(cache=True, inline="always")
def off_sup_count(pi):
    """Start of sup_count in state: supervisor: consecutive bad revolutions."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + pi[I_NSUP] + 4 * pi[I_DIRW] * pi[I_NORD] + 4 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 4 * pi[I_NORD] * pi[I_ONLINE] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sup_count(pi):
    """Length of sup_count in state (NSUP)."""
    return pi[I_NSUP]


@nb.njit(cache=True, inline="always")
def off_sup_gain(pi):
    """Start of sup_gain in state: supervisor: factor on the learning gain (1, 1/2, 0)."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 2 * pi[I_NSUP] + 4 * pi[I_DIRW] * pi[I_NORD] + 4 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 4 * pi[I_NORD] * pi[I_ONLINE] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sup_gain(pi):
    """Length of sup_gain in state (NSUP)."""
    return pi[I_NSUP]


@nb.njit(cache=True, inline="always")
def off_sup_events(pi):
    """Start of sup_events in state: supervisor: (revolution, unit, action) of each event (at most two per unit)."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 3 * pi[I_NSUP] + 4 * pi[I_DIRW] * pi[I_NORD] + 4 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 4 * pi[I_NORD] * pi[I_ONLINE] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def len_sup_events(pi):
    """Length of sup_events in state (6*NSUP)."""
    return 6 * pi[I_NSUP]


@nb.njit(cache=True, inline="always")
def state_size(pi):
    """Length of the state array of a program with these ints."""
    return N_FIXED_STATES + 6 * pi[I_NGRID] + pi[I_NMAP] + 4 * pi[I_NORD] + 9 * pi[I_NSUP] + 4 * pi[I_DIRW] * pi[I_NORD] + 4 * pi[I_NEST] * pi[I_NORD] + 2 * pi[I_NMAP] * pi[I_NORD] + 4 * pi[I_NORD] * pi[I_ONLINE] + 10 * pi[I_NORD] * pi[I_SCHED] + 2 * pi[I_CONTINUOUS] * pi[I_DIRW] * pi[I_NORD]
