"""Index layout of the simulator's flat parameter arrays (see :mod:`hdtorque.sim.core`)."""

__all__ = [
    "PLANT_LINEAR", "PLANT_PHYSICAL",
    "R_AMP_Q", "R_GEAR", "R_OFF_HI", "R_OFF_LO", "R_Q_SWITCH", "R_AMP_T", "R_FREQ_T",
    "R_PHASE_T", "R_CONST", "R_CYCLES", "N_REF",
    "IO_NOISE_STD", "IO_RESOLUTION", "IO_DAC_BITS", "IO_DAC_RANGE", "IO_DELAY", "IO_SEED",
    "IO_IDEAL_TRACKING", "IO_KIND", "N_IO",
    "ST_MODE", "ST_REVS", "ST_MAX_REVS", "ST_SPEED0", "ST_Q_SWITCH", "ST_Y_LIMIT", "ST_N_WEIGHTS",
    "N_STOP", "STOP_STEPS", "STOP_REVOLUTIONS", "STOP_VARIABLE_SPEED",
    "STATUS_DONE", "STATUS_TRACE_FULL", "STATUS_WEIGHTS_FULL", "STATUS_ROWS_FULL",
    "L_K", "L_NUPD", "L_NROWS", "L_QSTART", "L_PASSED", "L_ENDED", "L_RA", "N_LOOP",
    "CH_T", "CH_Q", "CH_SPEED", "CH_R", "CH_Y", "CH_U", "CH_UFF", "CH_DHAT", "CH_YTRUE",
    "CH_LOAD_SPEED", "N_CH",
]

# the plant kind and the sensor / D-A layout belong to the plant program
from ..plant.layout import (  # noqa: E402
    IO_DAC_BITS,
    IO_DAC_RANGE,
    IO_DELAY,
    IO_IDEAL_TRACKING,
    IO_KIND,
    IO_NOISE_STD,
    IO_RESOLUTION,
    IO_SEED,
    N_IO,
    PLANT_LINEAR,
    PLANT_PHYSICAL,
)

# reference r(t, q_m) = amp_q sin(q_m/N) + (q_m >= q_sw ? off_hi : off_lo)
#                      + amp_t sin(2 pi f t + phase) + const
R_AMP_Q = 0
R_GEAR = 1
R_OFF_HI = 2
R_OFF_LO = 3
R_Q_SWITCH = 4
R_AMP_T = 5
R_FREQ_T = 6
R_PHASE_T = 7
R_CONST = 8
R_CYCLES = 9   # > 1: the offset alternates every |q_switch| of travel, that many cycles
N_REF = 10

# when to stop
ST_MODE = 0
ST_REVS = 1        # complete motor revolutions to run (mode revolutions)
ST_MAX_REVS = 2    # upper bound on revolutions (variable speed)
ST_SPEED0 = 3      # |initial speed|, rad/s: variable speed stops below it after the switch
ST_Q_SWITCH = 4    # switching angle of eq. (18), rad
ST_Y_LIMIT = 5     # |y| or |state| above this is divergence
ST_N_WEIGHTS = 6   # columns of the learned state to record after each revolution
N_STOP = 8
STOP_STEPS = 0
STOP_REVOLUTIONS = 1
STOP_VARIABLE_SPEED = 2

# why run_loop returned
STATUS_DONE = 0
STATUS_TRACE_FULL = 1
STATUS_WEIGHTS_FULL = 2
STATUS_ROWS_FULL = 3

# where a run stands between two calls of run_loop (a run in chunks equals one run)
L_K = 0        # samples done
L_NUPD = 1     # learning updates recorded
L_NROWS = 2    # revolutions recorded
L_QSTART = 3   # q_m at sample 0, rad
L_PASSED = 4   # 1 once q_m passed the switching angle (variable speed)
L_ENDED = 5    # 1 once the run ended (stop rule, divergence or a full buffer)
L_RA = 6       # anchor (q_m / N, sin, cos) of the reference's sin(q_m / N) at 6..8
N_LOOP = 9

# recorded channels
CH_T = 0
CH_Q = 1        # motor angle, rad
CH_SPEED = 2    # motor speed, rad/s
CH_R = 3
CH_Y = 4        # measured torque, Nm
CH_U = 5        # command sent to the D/A converter, Nm
CH_UFF = 6
CH_DHAT = 7
CH_YTRUE = 8    # transmitted torque before the sensor, Nm
CH_LOAD_SPEED = 9  # load speed, rad/s (physical plant)
N_CH = 10
