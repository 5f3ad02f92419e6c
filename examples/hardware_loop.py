"""Run the paper's DOB-RLC controller from your own real-time loop.

Replace ``bench.read()`` and ``bench.apply(u)`` with your drivers (torque
sensor, motor encoder, D/A converter) and call ``ctrl.step`` once per sample
period (0.1024 ms by default). Here the simulated actuator on a constant-speed
test bench stands in for the hardware.
"""

import math

import numpy as np

from hdtorque.analysis import order_amplitudes
from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.plant import PhysicalActuator
from hdtorque.sim.open_loop import ActuatorBench


def main(revolutions: int = 10) -> None:
    ctrl = design_controller(ControllerSettings(name="dob-rlc")).controller()
    bench = ActuatorBench(PhysicalActuator(load="constant-speed"), ctrl.dt)
    r = 5.0                                      # torque reference, Nm
    log_q, log_e = [], []
    q_m = 0.0
    while abs(q_m) < revolutions * 2 * math.pi:
        y, q_m = bench.read()                    # sensors
        u = ctrl.step(r, y, q_m)                 # one sample of IMC + DOB-RLC
        bench.apply(u)                           # D/A converter
        log_q.append(q_m)
        log_e.append(r - y)
    q, e = np.array(log_q), np.array(log_e)
    n = int(np.argmax(np.abs(q) >= 2 * math.pi))             # first revolution
    m = int(np.argmax(np.abs(q) >= (revolutions - 1) * 2 * math.pi))  # last one
    print(f"order-2 error: first revolution {order_amplitudes(q[:n], e[:n], [2])[0]:.3f} Nm, "
          f"last {order_amplitudes(q[m:], e[m:], [2])[0]:.3f} Nm "
          f"after {ctrl.revolutions_learned} learning updates")


if __name__ == "__main__":
    main()
