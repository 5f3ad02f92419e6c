"""``hdtorque identify`` as functions: a file, or a simulated experiment, to a model and its JSON.

The identification itself is :func:`hdtorque.ident.identify`; this module
chooses the experiment's plant (the configuration's actuator on a
dynamometer, or P_n of eq. (1)), records where the data came from, compares
the fit with the models it should match, and writes the model file and the
Bode plot.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from .. import ident, paper
from ..config import Config
from ..errors import ParameterError
from ..plant.physical import PhysicalActuator

__all__ = ["PLANTS", "IdentifyRun", "identify_file", "identify_simulated"]

#: Plants of a simulated experiment.
PLANTS = ("actuator", "nominal")


@dataclasses.dataclass(frozen=True, eq=False)
class IdentifyRun:
    """An identification with its provenance and comparisons (the JSON of ``hdtorque identify``).

    Attributes
    ----------
    identification : Identification
    source : dict
        Where the data came from (file, or the simulated experiment's settings).
    reference : control system or None
        P_n of eq. (1) when the experiment was simulated.
    linearization : control system or None
        The actuator's linearization at the experiment's operating point.
    plant : str or None
        The simulated plant (:data:`PLANTS`), None for a file.
    """

    identification: ident.Identification
    source: dict
    reference: object = None
    linearization: object = None
    plant: str | None = None

    @property
    def fit(self) -> ident.RationalFit:
        """The fitted model."""
        return self.identification.fit

    def to_dict(self) -> dict:
        """Fit, source, experiment, the data's noise and the comparisons."""
        res = self.identification
        result = self.fit.to_dict()
        result["source"] = self.source
        if self.plant is not None:
            result["experiment"] = res.to_dict()
        if res.data_noise_rms is not None:
            result["data_noise_rms"] = res.data_noise_rms
        if self.reference is not None:
            result["reference"] = res.compare(self.reference)
        if self.linearization is not None:
            result["linearization"] = res.compare(self.linearization)
        return result

    def save_model(self, path: Path) -> Path:
        """Write the fitted model (TOML) for ``--set nominal.model_file=``."""
        ident.save_model(path, self.fit, metadata={
            "created_by": "hdtorque identify",
            "source": self.source["kind"] + (f" {self.plant}" if self.plant else "")})
        return Path(path)

    def plot(self, folder: Path, *, file: Path | None = None) -> Path:
        """Bode plot of the data against the fit (and P_n when simulated)."""
        from ..plots.ident import plot_fit_bode

        name = (f"identify_simulated_{self.plant}_bode.png" if self.plant
                else f"{Path(file).stem}_bode.png")
        return plot_fit_bode(self.fit, Path(folder) / name, reference=self.reference,
                             reference_label="P_n, eq. (1)")


def identify_file(file: Path, *, order: int = 4, num_order: int | None = None,
                  min_coherence: float | None = None, f_lo_hz: float | None = None,
                  f_hi_hz: float | None = None, period_samples: int | None = None,
                  hold: str = "zoh") -> IdentifyRun:
    """Identify from a CSV file of time data or of a frequency response."""
    res = ident.identify(file, order=order, num_order=num_order, min_coherence=min_coherence,
                         f_lo_hz=f_lo_hz, f_hi_hz=f_hi_hz, period_samples=period_samples,
                         hold=hold)
    source = {"kind": "file", "path": str(file), "estimator": res.frf.method}
    if min_coherence is not None:
        source["excluded"] = res.excluded
        source["min_coherence"] = min_coherence
    return IdentifyRun(res, source)


def identify_simulated(plant: str, config: Config | None = None, *, order: int = 4,
                       num_order: int | None = None, amplitude: float | None = None,
                       min_coherence: float | None = None, noise_std: float | None = None,
                       seed: int = 0, f_lo_hz: float | None = None,
                       f_hi_hz: float | None = None, hold: str = "zoh") -> IdentifyRun:
    """Run the identification experiment on a simulated plant.

    Parameters
    ----------
    plant : {"actuator", "nominal"}
        ``actuator``: the configuration's physical actuator on a dynamometer
        at ``scenario.initial_speed_rps`` (multisine shaped against P_n, drag
        offset, coherent lines, default coherence 0.8). ``nominal``: P_n of
        eq. (1) sampled with a zero-order hold, with added noise (default
        0.01 Nm).
    config : Config
        Actuator parameters and dynamometer speed (``actuator`` only).
    """
    if plant not in PLANTS:
        raise ParameterError(f"--plant must be one of {', '.join(PLANTS)}, got {plant!r}")
    band = {k: v for k, v in (("f_lo_hz", f_lo_hz), ("f_hi_hz", f_hi_hz)) if v is not None}
    if amplitude is not None:
        band["amplitude"] = amplitude
    if plant == "nominal":
        params = dataclasses.replace(ident.DEFAULT_MULTISINE, **band)
        noise = ident.DEFAULT_NOISE_STD if noise_std is None else noise_std
        res = ident.identify(ident.nominal_realization(params.dt), experiment=params,
                             order=order, num_order=num_order, boost=1.0, offset_nm=0.0,
                             min_coherence=min_coherence, drop_periods=1, hold=hold,
                             noise_std=noise, seed=seed)
        source = {"kind": "simulate", "plant": "P_n (eq. (1)), zoh at dt", "dt": params.dt,
                  "excitation": "multisine", "amplitude_nm": params.amplitude,
                  "noise_std_nm": noise, "seed": seed, "periods": params.periods,
                  "period_samples": params.period_samples}
        return IdentifyRun(res, source, paper.nominal_plant(), None, plant)
    cfg = Config() if config is None else config
    speed = -cfg.scenario.initial_speed_rps
    act = PhysicalActuator(cfg.plant, initial_speed_rps=speed, load="constant-speed")
    params = dataclasses.replace(ident.DEFAULT_ACTUATOR_MULTISINE, dt=paper.TS, **band)
    noise = 0.0 if noise_std is None else noise_std
    res = ident.identify(act, experiment=params, order=order, num_order=num_order,
                         min_coherence=(ident.DEFAULT_MIN_COHERENCE if min_coherence is None
                                        else min_coherence),
                         hold=hold, noise_std=noise, seed=seed)
    mean_torque = float(np.mean(res.data.y[res.drop_periods * res.excitation.period_samples:]))
    linearization = act.linearize(load="clamped", operating_speed_rps=speed,
                                  operating_torque=mean_torque)
    source = {"kind": "simulate", "plant": "physical actuator, load on a dynamometer",
              "dynamometer_speed_rps": speed, "dt": params.dt,
              "excitation": "log-spaced multisine shaped against P_n",
              "amplitude_nm": params.amplitude, "offset_nm": res.offset_nm,
              "sensor_noise_nm": cfg.plant.sensor_noise, "noise_std_nm": noise, "seed": seed,
              "periods": params.periods, "period_samples": params.period_samples}
    return IdentifyRun(res, source, paper.nominal_plant(), linearization, plant)
