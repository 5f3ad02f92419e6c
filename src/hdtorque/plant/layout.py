"""Index layout of the plant programs' arrays (see :mod:`hdtorque.plant.program`).

* ``io``: the sensor and D/A converter of every plant, and the plant kind flag;
* ``pf``: the physical actuator's parameters (``PP_*``) or the linear plant's
  disturbance (``LP_*``);
* ``x``: the physical actuator's state (``X_*``) and the D/A converter's held
  command ``X_HELD`` (both plants).
"""

__all__ = [
    "PLANT_LINEAR", "PLANT_PHYSICAL",
    "IO_NOISE_STD", "IO_RESOLUTION", "IO_DAC_BITS", "IO_DAC_RANGE", "IO_DELAY", "IO_SEED",
    "IO_IDEAL_TRACKING", "IO_KIND", "IO_DAC_LSB", "N_IO",
    "LP_Q0", "LP_SPEED", "LP_STEP", "LP_T_STEP", "LP_NHARM", "X_HELD", "X_SQ", "X_CQ", "X_QSC",
    "X_TS", "X_DGEAR", "X_MEASURED", "X_QA", "X_LA", "N_XS",
    "PP_GEAR", "PP_JM", "PP_JL", "PP_BM", "PP_TC", "PP_WS", "PP_C", "PP_WE", "PP_ZE",
    "PP_G", "PP_K1", "PP_K2", "PP_K3", "PP_D1", "PP_D2", "PP_T1", "PP_T2", "PP_NSUB",
    "PP_CLAMP", "PP_NKE", "PP_KE_INTEGER", "PP_KE_TRIG", "PP_INV_JM", "PP_INV_JL", "PP_WE2",
    "PP_2ZW", "PP_INV_WS", "PP_KE_MMAX", "PP_NSEG", "PP_SEG", "N_PP_FIXED", "MAX_KE",
    "KE_DENSE_MAX", "X_TM", "X_DTM", "X_THM", "X_WM", "X_THL", "X_WL", "N_X", "X_SAMPLE",
    "PP_EXP", "PP_EXP_H", "EXP_ORDER", "EXP_HISTORY", "EXP_SLIDING", "EXP_BAND", "EXP_E", "EXP_BU",
    "EXP_BA", "EXP_W",
    "EXP_STRIDE", "X_HN", "X_HSEG", "X_HGM", "X_HGL",
]

PLANT_LINEAR = 0
PLANT_PHYSICAL = 1

# sensor, D/A converter and computation delay (every plant)
IO_NOISE_STD = 0     # torque-sensor noise, Nm rms
IO_RESOLUTION = 1    # torque-sensor resolution, Nm (0: none)
IO_DAC_BITS = 2      # D/A converter bits (0: ideal)
IO_DAC_RANGE = 3     # D/A full scale, +- Nm (load side)
IO_DELAY = 4         # samples of computation delay (0 or 1)
IO_SEED = 5          # noise seed
IO_IDEAL_TRACKING = 6  # 1: the sensed torque is forced to equal r (physical plant only)
IO_KIND = 7          # PLANT_LINEAR or PLANT_PHYSICAL
IO_DAC_LSB = 8       # D/A step, Nm: 2 x range / 2^bits (0: ideal)
N_IO = 9

# linear plant: [q0, speed, step, t_step, n_harm, (order, amp, phase) * n_harm,
#                n_sin, (amp, freq_hz, phase) * n_sin]
LP_Q0 = 0
LP_SPEED = 1   # motor speed, rad/s
LP_STEP = 2
LP_T_STEP = 3
LP_NHARM = 4

PP_GEAR = 0   # gear ratio N
PP_JM = 1     # motor + wave-generator inertia, load side, kg m^2
PP_JL = 2     # load inertia, kg m^2
PP_BM = 3     # motor viscous friction, load side, Nm s/rad
PP_TC = 4     # motor Coulomb friction, load side, Nm
PP_WS = 5     # Coulomb smoothing speed, load side, rad/s
PP_C = 6      # structural damping across the compliance, Nm s/rad
PP_WE = 7     # drive-electronics natural frequency, rad/s
PP_ZE = 8     # drive-electronics damping ratio
PP_G = 9      # pendulum gravity torque peak, Nm
PP_K1 = 10    # series stiffness below the first breakpoint, Nm/rad
PP_K2 = 11    # ... between the breakpoints
PP_K3 = 12    # ... above the second breakpoint
PP_D1 = 13    # twist at the first breakpoint, rad
PP_D2 = 14    # twist at the second breakpoint, rad
PP_T1 = 15    # torque at the first breakpoint, Nm
PP_T2 = 16    # torque at the second breakpoint, Nm
PP_NSUB = 17  # RK4 sub-steps per sample
PP_CLAMP = 18  # 1: load speed imposed (0: clamped, else a dynamometer)
PP_NKE = 19   # number of kinematic-error harmonics
PP_KE_INTEGER = 20  # 1 when the orders are integers sorted ascending (fast recurrence)
PP_KE_TRIG = 21     # cos(phase), sin(phase) per harmonic, 16 harmonics at most
PP_INV_JM = 53      # 1 / J_m (precomputed for the hot loop)
PP_INV_JL = 54      # 1 / J_L
PP_WE2 = 55         # w_e^2
PP_2ZW = 56         # 2 z_e w_e
PP_INV_WS = 57      # 1 / coulomb_speed
PP_KE_MMAX = 58     # integer orders <= KE_DENSE_MAX: the highest (its dense table follows the
                    # harmonics: a cos(phi), a m cos(phi), a sin(phi), -a m sin(phi) for
                    # m = 0..: two pairs per order); -1: no table
PP_NSEG = 59        # segments of the dynamometer's speed schedule (0: constant speed)
PP_SEG = 60         # offset of the schedule's (end sample, mean load acceleration rad/s^2,
#                     shape) per segment, after the harmonics and their dense table
PP_EXP = 61         # offset of the exponential integrator's tables (0: none, RK4 only)
PP_EXP_H = 62       # the step they were built for, s (dt / substeps; another step: RK4)
N_PP_FIXED = 63     # (order, amplitude rad, phase rad) per harmonic follow
MAX_KE = 16
KE_DENSE_MAX = 32   # highest integer order of the dense table

X_TM = 0      # motor torque from the drive electronics, Nm (load side)
X_DTM = 1     # its derivative, Nm/s
X_THM = 2     # motor angle referred to the load, q_m / N, rad
X_WM = 3      # its speed, rad/s
X_THL = 4     # load angle, rad
X_WL = 5      # load speed, rad/s
N_X = 6
X_HELD = 6    # command held by the D/A converter (the one-sample delay), Nm
X_SQ = 7      # sin(q_m) and cos(q_m) at the motor angle X_QSC (load side), computed by
X_CQ = 8      # the sensor read and reused by the first RK4 stage of the same sample
X_QSC = 9
X_TS = 10     # the sensor read's transmitted torque and reaction factor at that state, reused
X_DGEAR = 11  # by the first RK4 stage (the same numbers it would compute)
X_MEASURED = 12  # 1 from the sensor read to the next step: X_TS, X_DGEAR hold for the state
X_QA = 13     # anchor of q_m's sin / cos: (q_m, sin, cos) at 13..15, exact libm values that
X_LA = 16     # later angles are rotated from; (theta_L, sin, cos) of the load at 16..18
X_SAMPLE = 19  # samples advanced so far (the clock of the dynamometer's speed schedule)
X_HN = 20     # exponential integrator: points in its history (0 at the start; it steps with
X_HSEG = 21   # EXP_HISTORY of them), the stiffness segment of its split (0, 1, 2), and per point,
X_HGM = 22    # the most recent first (EXP_HISTORY each): the nonlinear motor and load
X_HGL = X_HGM + 4  # accelerations of that split (rad/s^2)
N_XS = X_HGL + 4  # length of a plant program's state x

# exponential integrator (:mod:`hdtorque.plant.exponential`): per stiffness segment, a block of
# EXP_STRIDE numbers from pf[PP_EXP]: the 6 x 6 transition matrix e^{hA} (by columns), h phi_1(hA) b
# (the command's column), h phi_1(hA) e_wL (the dynamometer's acceleration), then for each of
# the EXP_ORDER points of the history (the current one first) the weights of its motor and
# load accelerations (6 + 6)
EXP_ORDER = 5       # the Adams-Bashforth order (the kernel is written out for 5)
EXP_HISTORY = EXP_ORDER - 1
EXP_BAND = 0.05     # Nm: steps are RK4 within two steps' motion and this of a spring breakpoint
EXP_SLIDING = 32.0  # below this |omega_m| / coulomb_speed (the friction's sigmoid) steps are RK4
EXP_E = 0
EXP_BU = 36
EXP_BA = 42
EXP_W = 48
EXP_STRIDE = EXP_W + 12 * EXP_ORDER
