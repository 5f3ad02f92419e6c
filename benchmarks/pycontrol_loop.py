"""The IMC loop on the physical actuator, built the python-control way.

Two discrete-time ``control.nlsys`` blocks (sample period ``dt``) connected by
``control.interconnect`` and run with ``control.input_output_response``:

* ``actuator``: the physical harmonic-drive model of
  :mod:`hdtorque.plant.physical_kernel` re-written in plain Python (``math``
  on floats). Output at sample k: the transmitted torque y[k] and the motor
  angle q_m[k], from the state x[k] only (no feedthrough of u). Update:
  x[k+1] = RK4 over one sample period with ``substeps`` sub-steps and u[k]
  held (zero-order hold).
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
(:meth:`hdtorque.plant.physical.PhysicalActuator.parameter_array`, plain numpy)
and the design's matrices are read.
"""

from __future__ import annotations

import math

import control
import numpy as np

from hdtorque.plant.layout import (
    N_PP_FIXED,
    PP_BM,
    PP_C,
    PP_CLAMP,
    PP_D1,
    PP_D2,
    PP_G,
    PP_GEAR,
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


class PythonActuator:
    """The physical actuator's equations and RK4 integrator in plain Python.

    Parameters
    ----------
    pp : ndarray
        Parameter array of :meth:`PhysicalActuator.parameter_array`.
    """

    def __init__(self, pp):
        p = [float(v) for v in pp]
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

    def advance(self, x, u, dt):
        """State after one sample period with u held: ``nsub`` classical RK4 steps."""
        h = dt / self.nsub
        f = self.derivative
        x0, x1, x2, x3, x4, x5 = x
        for _ in range(self.nsub):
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
            x0 = x0 + s * (a0 + 2 * b0 + 2 * c0 + d0)
            x1 = x1 + s * (a1 + 2 * b1 + 2 * c1 + d1)
            x2 = x2 + s * (a2 + 2 * b2 + 2 * c2 + d2)
            x3 = x3 + s * (a3 + 2 * b3 + 2 * c3 + d3)
            x4 = x4 + s * (a4 + 2 * b4 + 2 * c4 + d4)
            x5 = x5 + s * (a5 + 2 * b5 + 2 * c5 + d5)
        return [x0, x1, x2, x3, x4, x5]

    def measure(self, x):
        """Sensed torque y (Nm) and motor angle q_m (rad) at state x."""
        _, _, thm, wm, thl, wl = x
        ts, _ = self.transmitted_torque(wm, thl, wl, thm)
        return ts, self.n * thm

    def initial_state(self, initial_speed, q0=0.0):
        """Zero twist and twist rate at q0 (rad) with the motor speed (rad/s, motor side)."""
        thm = q0 / self.n
        wm = initial_speed / self.n
        e, de = self.kinematic_error(q0)
        thl = thm + e
        wl = 0.0 if self.clamped else (1.0 + self.n * de) * wm
        return np.array([0.0, 0.0, thm, wm, thl, wl])


def actuator_block(plant: PythonActuator, dt: float) -> control.NonlinearIOSystem:
    """Discrete ``nlsys`` of the actuator: input u, outputs y and q_m, six states."""

    def updfcn(t, x, u, params):
        return plant.advance(x.tolist(), float(u[0]), dt)

    def outfcn(t, x, u, params):
        return plant.measure(x.tolist())

    return control.nlsys(updfcn, outfcn, inputs=["u"], outputs=["y", "q_m"],
                         states=["tau_m", "dtau_m", "theta_m", "omega_m", "theta_L", "omega_L"],
                         dt=dt, name="actuator")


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
    plant = PythonActuator(actuator.parameter_array())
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
