"""The IMC loop on the physical actuator, built the python-control way.

Two discrete-time ``control.nlsys`` blocks (sample period ``dt``) connected by
``control.interconnect`` and run with ``control.input_output_response``:

* ``actuator``: the physical harmonic-drive model of
  :mod:`hdtorque.plant.physical_kernel` re-written in plain Python (``math``
  on floats). Output at sample k: the transmitted torque y[k] and the motor
  angle q_m[k], from the state x[k] only (no feedthrough of u). Update:
  x[k+1] from x[k] over one sample period with ``substeps`` sub-steps and u[k]
  held (zero-order hold), by the plant's integrator (``plant.integrator``):
  classical RK4, or the exponential Adams-Bashforth of order 5 whose history
  (the nonlinear accelerations of the last samples) is part of the block's
  state, its tables from :func:`hdtorque.plant.exponential.exponential_tables`
  (numpy and scipy).
* ``imc``: the IMC controller of :func:`hdtorque.controllers.kernels._imc_output`
  with numpy state-space filters K = Q_im P_n^-1 and M = P_n. It evaluates the
  reference r[k] = r(t_k, q_m[k]) from the plant's q_m output, then
  ``u = (C_K x_K + D_K (r - y + C_M x_M)) / (1 - D_K D_M)`` (direct feedthrough
  from y), and updates ``x_K <- A_K x_K + B_K e``, ``x_M <- A_M x_M + B_M u``
  with ``e = r - y + y_m``, ``y_m = C_M x_M + D_M u``.

python-control evaluates, per sample, all block outputs by a fixed-point pass
over the interconnection (the plant's outputs do not depend on u, so the loop
is well posed), then every block's update with those signals: the order of
operations of hdtorque's compiled core (y, q_m -> r -> u -> advance the plant
with u held).

None of hdtorque's compiled kernels is called here: only the parameter array
(:meth:`hdtorque.plant.physical.PhysicalActuator.parameter_array`, plain numpy),
the exponential integrator's tables (plain numpy) and the design's matrices
are read.
"""

from __future__ import annotations

import math

import control
import numpy as np

from hdtorque.plant.exponential import exponential_tables
from hdtorque.plant.layout import (
    EXP_BA,
    EXP_BAND,
    EXP_BU,
    EXP_HISTORY,
    EXP_SLIDING,
    EXP_STRIDE,
    EXP_W,
    N_PP_FIXED,
    PP_BM,
    PP_C,
    PP_CLAMP,
    PP_D1,
    PP_D2,
    PP_G,
    PP_GEAR,
    PP_INV_JL,
    PP_INV_JM,
    PP_INV_WS,
    PP_JL,
    PP_JM,
    PP_K1,
    PP_K2,
    PP_K3,
    PP_KE_INTEGER,
    PP_KE_TRIG,
    PP_NKE,
    PP_NSUB,
    PP_T1,
    PP_T2,
    PP_TC,
    PP_WE,
    PP_WS,
    PP_ZE,
)

__all__ = ["PythonActuator", "imc_block", "actuator_block", "closed_loop", "run"]

TWO_PI = 2.0 * math.pi


H = 6  # the history's first state: count, segment, then EXP_HISTORY per array
H_GM, H_GL = (H + 2 + i * EXP_HISTORY for i in range(2))
N_STATES = H_GL + EXP_HISTORY


class PythonActuator:
    """The physical actuator's equations and integrators in plain Python.

    Parameters
    ----------
    pp : ndarray
        Parameter array of :meth:`PhysicalActuator.parameter_array`.
    tables : ndarray, optional
        The exponential integrator's tables for the sub-step (None: RK4).
    """

    def __init__(self, pp, tables=None):
        self.tables = None if tables is None else [float(v) for v in tables]
        p = [float(v) for v in pp]
        self.inv_jm, self.inv_jl, self.inv_ws = p[PP_INV_JM], p[PP_INV_JL], p[PP_INV_WS]
        self.n = p[PP_GEAR]
        self.jm, self.jl = p[PP_JM], p[PP_JL]
        self.bm, self.tc, self.ws = p[PP_BM], p[PP_TC], p[PP_WS]
        self.c = p[PP_C]
        self.we, self.ze = p[PP_WE], p[PP_ZE]
        self.g = p[PP_G]
        self.k1, self.k2, self.k3 = p[PP_K1], p[PP_K2], p[PP_K3]
        self.d1, self.d2 = p[PP_D1], p[PP_D2]
        self.t1, self.t2 = p[PP_T1], p[PP_T2]
        self.nsub = int(p[PP_NSUB])
        self.clamped = p[PP_CLAMP] > 0.5
        nke = int(p[PP_NKE])
        self.integer_orders = p[PP_KE_INTEGER] > 0.5
        # (order, amplitude, phase, cos(phase), sin(phase)) per harmonic, ascending order
        self.ke = [(p[N_PP_FIXED + 3 * i], p[N_PP_FIXED + 3 * i + 1], p[N_PP_FIXED + 3 * i + 2],
                    p[PP_KE_TRIG + 2 * i], p[PP_KE_TRIG + 2 * i + 1]) for i in range(nke)]

    def spring_torque(self, delta):
        """Piecewise-linear series stiffness f(delta), Nm."""
        a = abs(delta)
        if a <= self.d1:
            f = self.k1 * a
        elif a <= self.d2:
            f = self.t1 + self.k2 * (a - self.d1)
        else:
            f = self.t2 + self.k3 * (a - self.d2)
        return f if delta >= 0.0 else -f

    def kinematic_error(self, q):
        """theta_ke(q_m), rad, and its derivative with respect to q_m."""
        e = 0.0
        de = 0.0
        if self.integer_orders:
            # sin(m q), cos(m q) by angle addition from one sin/cos pair, as the kernel does
            s1 = math.sin(q)
            c1 = math.cos(q)
            sk, ck = 0.0, 1.0
            m = 0
            for order, amp, _, cp, sp in self.ke:
                target = int(order)
                while m < target:
                    sk, ck = sk * c1 + ck * s1, ck * c1 - sk * s1
                    m += 1
                e += amp * (sk * cp + ck * sp)
                de += amp * order * (ck * cp - sk * sp)
            return e, de
        for order, amp, phase, _, _ in self.ke:
            arg = order * q + phase
            e += amp * math.sin(arg)
            de += amp * order * math.cos(arg)
        return e, de

    def transmitted_torque(self, wm, thl, wl, thm):
        """Torque through gear and sensor, Nm, and the reaction factor on the motor."""
        e, de = self.kinematic_error(self.n * thm)
        dgear = 1.0 + self.n * de
        delta = thm + e - thl
        ddelta = dgear * wm - wl
        return self.spring_torque(delta) + self.c * ddelta, dgear

    def derivative(self, u, tm, dtm, thm, wm, thl, wl):
        """Right-hand side of the actuator's equations."""
        we = self.we
        ddtm = we * we * (u - tm) - 2.0 * self.ze * we * dtm
        ts, dgear = self.transmitted_torque(wm, thl, wl, thm)
        v = wm / self.ws
        fric = self.bm * wm + self.tc * v / math.sqrt(1.0 + v * v)
        dwm = (tm - dgear * ts - fric) / self.jm
        if self.clamped:  # load speed imposed, as in the kernel
            dwl = 0.0
            dthl = wl
        else:
            dwl = (ts + self.g * math.sin(thl)) / self.jl
            dthl = wl
        return dtm, ddtm, wm, dwm, dthl, dwl

    def rk4(self, x, u, h):
        """One classical RK4 step of length ``h`` from the 6-state ``x``."""
        f = self.derivative
        x0, x1, x2, x3, x4, x5 = x
        a0, a1, a2, a3, a4, a5 = f(u, x0, x1, x2, x3, x4, x5)
        b0, b1, b2, b3, b4, b5 = f(
            u, x0 + 0.5 * h * a0, x1 + 0.5 * h * a1, x2 + 0.5 * h * a2,
            x3 + 0.5 * h * a3, x4 + 0.5 * h * a4, x5 + 0.5 * h * a5)
        c0, c1, c2, c3, c4, c5 = f(
            u, x0 + 0.5 * h * b0, x1 + 0.5 * h * b1, x2 + 0.5 * h * b2,
            x3 + 0.5 * h * b3, x4 + 0.5 * h * b4, x5 + 0.5 * h * b5)
        d0, d1, d2, d3, d4, d5 = f(
            u, x0 + h * c0, x1 + h * c1, x2 + h * c2, x3 + h * c3, x4 + h * c4,
            x5 + h * c5)
        s = h / 6.0
        return [x0 + s * (a0 + 2 * b0 + 2 * c0 + d0), x1 + s * (a1 + 2 * b1 + 2 * c1 + d1),
                x2 + s * (a2 + 2 * b2 + 2 * c2 + d2), x3 + s * (a3 + 2 * b3 + 2 * c3 + d3),
                x4 + s * (a4 + 2 * b4 + 2 * c4 + d4), x5 + s * (a5 + 2 * b5 + 2 * c5 + d5)]

    def segment(self, f):
        """Stiffness segment (0, 1, 2) of the spring torque f, Nm."""
        a = abs(f)
        return 0 if a <= self.t1 else (1 if a <= self.t2 else 2)

    def exponential(self, x, u, h):
        """One exponential Adams-Bashforth step (order 5) of the full state ``x`` (a list), as
        the kernel takes it: RK4 while the history fills and near the spring's breakpoints;
        the split on the spring's segment at the step before."""
        tm, dtm, thm, wm, thl, wl = x[:6]
        ts, dgear = self.transmitted_torque(wm, thl, wl, thm)
        seg = int(x[H + 1])
        ks = (self.k1, self.k2, self.k3)
        k = ks[seg]
        d = thm - thl
        tlin = k * d + self.c * (wm - wl)
        v = wm * self.inv_ws
        gm = (tlin - self.tc * v / math.sqrt(1.0 + v * v) - dgear * ts) * self.inv_jm
        gl = 0.0 if self.clamped else (self.g * math.sin(thl) - tlin + ts) * self.inv_jl
        hm = x[H_GM:H_GM + EXP_HISTORY]
        hl = x[H_GL:H_GL + EXP_HISTORY]
        rate = dgear * wm - wl
        fs = ts - self.c * rate
        new_seg = self.segment(fs)
        a = abs(fs)
        band = 2.0 * h * abs(k * rate) + EXP_BAND
        out = list(x)
        sliding = abs(v) < EXP_SLIDING and self.tc > 0.0
        if (x[H] >= EXP_HISTORY and new_seg == seg and not sliding
                and abs(a - self.t1) > band and abs(a - self.t2) > band):
            T = self.tables
            o = seg * EXP_STRIDE
            # e^{hA} by columns: a_ij at o + 6 j + i
            new = [T[o] * tm + T[o + 6] * dtm + T[o + EXP_BU] * u,
                   T[o + 1] * tm + T[o + 7] * dtm + T[o + EXP_BU + 1] * u]
            for i in range(2, 6):
                e = o + i
                w = o + EXP_W + i
                r = (T[e] * tm + T[e + 6] * dtm + T[e + 12] * thm + T[e + 18] * wm
                     + T[e + 24] * thl + T[e + 30] * wl)
                r += (T[w + 12] * hm[0] + T[w + 18] * hl[0] + T[w + 24] * hm[1]
                      + T[w + 30] * hl[1] + T[w + 36] * hm[2] + T[w + 42] * hl[2]
                      + T[w + 48] * hm[3] + T[w + 54] * hl[3])
                r += T[w] * gm + T[w + 6] * gl
                new.append(r + (T[o + EXP_BU + i] * u + T[o + EXP_BA + i] * 0.0))
            out[:6] = new
        else:
            out[:6] = self.rk4(x[:6], u, h)
            if new_seg != seg:  # the history restarts from this point, in the new split
                dk = ks[new_seg] - k
                gm += dk * d * self.inv_jm
                if not self.clamped:
                    gl -= dk * d * self.inv_jl
                out[H + 1] = new_seg
                out[H] = 1.0
            else:
                out[H] += 1.0
        out[H_GM:H_GM + EXP_HISTORY] = [gm] + hm[:EXP_HISTORY - 1]
        out[H_GL:H_GL + EXP_HISTORY] = [gl] + hl[:EXP_HISTORY - 1]
        return out

    def advance(self, x, u, dt):
        """State after one sample period with u held: ``nsub`` steps of the integrator."""
        h = dt / self.nsub
        x = list(x)
        for _ in range(self.nsub):
            x = self.rk4(x, u, h) if self.tables is None else self.exponential(x, u, h)
        return x

    def measure(self, x):
        """Sensed torque y (Nm) and motor angle q_m (rad) at state x."""
        _, _, thm, wm, thl, wl = x[:6]
        ts, _ = self.transmitted_torque(wm, thl, wl, thm)
        return ts, self.n * thm

    def initial_state(self, initial_speed, q0=0.0):
        """Zero twist and twist rate at q0 (rad) with the motor speed (rad/s, motor side)."""
        thm = q0 / self.n
        wm = initial_speed / self.n
        e, de = self.kinematic_error(q0)
        thl = thm + e
        wl = 0.0 if self.clamped else (1.0 + self.n * de) * wm
        x = np.zeros(6 if self.tables is None else N_STATES)
        x[:6] = [0.0, 0.0, thm, wm, thl, wl]
        return x


def actuator_block(plant: PythonActuator, dt: float) -> control.NonlinearIOSystem:
    """Discrete ``nlsys`` of the actuator: input u, outputs y and q_m, six states."""

    def updfcn(t, x, u, params):
        return plant.advance(x.tolist(), float(u[0]), dt)

    def outfcn(t, x, u, params):
        return plant.measure(x.tolist())

    states = ["tau_m", "dtau_m", "theta_m", "omega_m", "theta_L", "omega_L"]
    if plant.tables is not None:
        states += ["history_n", "history_segment"] + [
            f"{name}{j}" for name in ("g_m", "g_L")
            for j in range(EXP_HISTORY)]
    return control.nlsys(updfcn, outfcn, inputs=["u"], outputs=["y", "q_m"],
                         states=states, dt=dt, name="actuator")


def imc_block(design, reference, dt: float) -> control.NonlinearIOSystem:
    """Discrete ``nlsys`` of IMC with the reference r(t, q_m): inputs y, q_m; outputs u, r."""
    K, M = design.k, design.model
    AK, BK, CK, DK = K.A, K.B, K.C, float(K.D)
    AM, BM, CM, DM = M.A, M.B, M.C, float(M.D)
    nk = K.order
    den = 1.0 - DK * DM
    ref = reference
    q_switch = max(ref.q_switch, -1e300)

    def r_of(t, q):
        off = ref.offset_hi if q >= q_switch else ref.offset_lo
        return (ref.amp_q * math.sin(q / ref.gear_ratio) + off
                + ref.amp_t * math.sin(TWO_PI * ref.freq_t_hz * t + ref.phase_t) + ref.const)

    def law(t, x, u):
        y, q = float(u[0]), float(u[1])
        xk, xm = x[:nk], x[nk:]
        r = r_of(t, q)
        ymx = float(CM @ xm)
        u_fb = (float(CK @ xk) + DK * (r - y + ymx)) / den
        return u_fb, r, y, ymx, xk, xm

    def outfcn(t, x, u, params):
        u_fb, r, *_ = law(t, x, u)
        return [u_fb, r]

    def updfcn(t, x, u, params):
        u_fb, r, y, ymx, xk, xm = law(t, x, u)
        e = r - y + (ymx + DM * u_fb)
        return np.concatenate([AK @ xk + BK * e, AM @ xm + BM * u_fb])

    states = [f"xK{i}" for i in range(nk)] + [f"xM{i}" for i in range(M.order)]
    return control.nlsys(updfcn, outfcn, inputs=["y", "q_m"], outputs=["u", "r"],
                         states=states, dt=dt, name="imc")


def closed_loop(actuator, design, reference):
    """The interconnected loop and its initial state.

    Parameters
    ----------
    actuator : hdtorque.plant.physical.PhysicalActuator
        Source of the parameters and initial condition.
    design : hdtorque.controllers.ImcDesign
    reference : hdtorque.sim.Reference

    Returns
    -------
    (control.InterconnectedSystem, ndarray)
    """
    dt = design.dt
    pp = actuator.parameter_array()
    tables = None
    if actuator.params.integrator == "exponential":
        tables = exponential_tables(pp, dt / actuator.params.substeps, actuator.clamped)
    plant = PythonActuator(pp, tables)
    x0_plant = plant.initial_state(actuator.initial_speed, actuator.q0)
    act_sys = actuator_block(plant, dt)
    imc_sys = imc_block(design, reference, dt)
    loop = control.interconnect([act_sys, imc_sys], inputs=[], outputs=["y", "u", "r", "q_m"],
                                dt=dt, name="imc loop")
    x0 = np.concatenate([x0_plant, np.zeros(imc_sys.nstates)])
    return loop, x0


def run(loop, x0, n_samples: int, dt: float):
    """``control.input_output_response`` over samples 0 .. n_samples-1."""
    timepts = np.arange(n_samples) * dt
    return control.input_output_response(loop, timepts, inputs=np.zeros((0, n_samples)),
                                         initial_state=x0)
