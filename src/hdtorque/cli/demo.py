"""``hdtorque demo``: the main job on built-in defaults."""

from __future__ import annotations

import typer

from . import app

__all__ = ["demo"]


@app.command()
def demo(
    wc: float = typer.Option(None, help="IMC pole wc, rad/s (default: hdtorque's DEFAULT_WC)."),
    amplitude: float = typer.Option(1.0, help="Ripple disturbance amplitude A, Nm."),
    speed_rps: float = typer.Option(11.4, help="Motor speed, rev/s."),
    revolutions: int = typer.Option(12, help="Motor revolutions to simulate."),
) -> None:
    """IMC on the nominal plant under d = A cos(2 q_m); prints the order-2 error amplitude."""
    from ..analysis import mean_order_amplitude, revolution_metrics
    from ..controllers import DEFAULT_WC, ImcParams, design_imc
    from ..plant import Harmonic, LinearPlant
    from ..sim import simulate

    design = design_imc(ImcParams(wc=DEFAULT_WC if wc is None else wc))
    plant = LinearPlant(speed_rps=-abs(speed_rps), harmonics=(Harmonic(order=2,
                                                                        amplitude=amplitude),))
    res = simulate(plant, design, revolutions=revolutions)
    metrics = revolution_metrics(res.t, res.q_m, res.e)
    a2 = mean_order_amplitude(metrics, 2, first=2)
    typer.echo(f"IMC (wc = {design.params.wc:.1f} rad/s) on P_n, d = {amplitude:g} cos(2 q_m) "
               f"at {abs(speed_rps):g} rps: order-2 error amplitude {a2:.4f} Nm "
               f"(mean of revolutions 3-{len(metrics)})")
