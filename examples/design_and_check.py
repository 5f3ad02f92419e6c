"""Design IMC + DOB-RLC on P_n, look at the realizations, simulate the paper's experiment."""

from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config


def main() -> None:
    for name in ("imc", "dob-rlc"):
        run = run_scenario(load_config(overrides=[f'controller.name="{name}"']))
        a2 = mean_order_amplitude(run.revolutions, 2, first=4)
        print(f"{name:8s} order-2 error, revolutions 5-{len(run.revolutions)}: {a2:.3f} Nm")
    design = run.design
    print("Q_im P_n^-1 realized with", design.imc.k.order, "states, method", design.imc.k.method)
    print("Q_do:", design.dob.q_do_zpk[1].round(1), "(poles, rad/s)")


if __name__ == "__main__":
    main()
