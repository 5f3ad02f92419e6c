"""Results of a closed-loop simulation."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import DataError

__all__ = ["SimulationResult", "runtime_warnings", "LIMITED_SHARE"]

#: Share of the samples with a limited command beyond which a run is reported as saturated.
LIMITED_SHARE = 0.01


@dataclasses.dataclass(frozen=True, eq=False)
class SimulationResult:
    """One closed-loop run: sampled signals, per-revolution metrics, what was learned.

    The sampled signals are None when the run was made without a trace
    (``simulate(..., trace=False)``); ``revolutions``, ``weights`` and the
    summary numbers are always there.

    Attributes
    ----------
    t : ndarray
        Sample times, s.
    q_m : ndarray
        Motor angle, rad.
    speed : ndarray
        Motor speed, rad/s (signed).
    r, y, u : ndarray
        Reference, measured torque and command at the D/A, Nm.
    u_ff, d_hat : ndarray
        Learned feedforward and DOB estimate of eq. (6), Nm.
    y_true : ndarray
        Transmitted torque before sensor noise and quantization, Nm.
    load_speed : ndarray
        Load speed, rad/s (physical plant; zeros for a linear plant).
    weights : ndarray
        Learned state after each completed revolution, shape (updates, n).
    dt : float
        Sample period, s.
    controller : str
        Controller name.
    diverged_at : int or None
        Sample index at which the run diverged.
    wall_s : float
        Wall-clock time of the compiled loop, s (compilation excluded).
    samples : int
        Samples run.
    revolutions : list of RevolutionMetrics
        Metrics of each complete motor revolution, computed as the run went
        (:func:`hdtorque.analysis.revolution_metrics` of the trace).
    faults : dict
        The controller's guard counters at the end (``invalid_samples``,
        ``fault_entries``, ``limited_commands``, ``supervisor_trips``).
    supervisor_events : list of dict
        ``{"revolution", "order", "action"}`` of every supervisor trip.
    online_gain : list of dict
        ``dob-rlc-pc`` with ``pc_online_gain``: the final online estimate of
        the learning-loop gain per order
        (:func:`hdtorque.controllers.program.online_gain_status`); else empty.
    """

    weights: np.ndarray
    dt: float
    controller: str
    diverged_at: int | None
    wall_s: float
    samples: int
    revolutions: list = dataclasses.field(default_factory=list)
    faults: dict = dataclasses.field(default_factory=dict)
    supervisor_events: list = dataclasses.field(default_factory=list)
    online_gain: list = dataclasses.field(default_factory=list)
    t: np.ndarray | None = None
    q_m: np.ndarray | None = None
    speed: np.ndarray | None = None
    r: np.ndarray | None = None
    y: np.ndarray | None = None
    u: np.ndarray | None = None
    u_ff: np.ndarray | None = None
    d_hat: np.ndarray | None = None
    y_true: np.ndarray | None = None
    load_speed: np.ndarray | None = None

    @property
    def has_trace(self) -> bool:
        """True when the sampled signals were recorded."""
        return self.t is not None

    @property
    def e(self) -> np.ndarray | None:
        """Tracking error e = r - y, Nm (None without a trace)."""
        return None if self.r is None else self.r - self.y

    @property
    def diverged(self) -> bool:
        """True when the run stopped on divergence."""
        return self.diverged_at is not None

    @property
    def sim_time_s(self) -> float:
        """Simulated time, s."""
        return float(self.samples * self.dt)

    @property
    def real_time_factor(self) -> float:
        """Simulated time over wall-clock time."""
        return self.sim_time_s / self.wall_s if self.wall_s > 0 else float("inf")

    def to_dict(self, *, signals: bool = False) -> dict:
        """Plain-JSON summary; ``signals=True`` adds the sampled arrays."""
        d = {"controller": self.controller, "dt": self.dt, "samples": self.samples,
             "diverged": self.diverged, "sim_time_s": self.sim_time_s, "wall_s": self.wall_s,
             "real_time_factor": self.real_time_factor, "faults": dict(self.faults),
             "supervisor_events": [dict(e) for e in self.supervisor_events]}
        if self.online_gain:
            d["online_gain"] = [dict(e) for e in self.online_gain]
        if signals:
            if not self.has_trace:
                raise DataError("signals=True needs a run with a trace, got trace=False")
            for f in ("t", "q_m", "speed", "r", "y", "u", "u_ff", "d_hat"):
                d[f] = getattr(self, f).tolist()
        return d


def runtime_warnings(result: SimulationResult) -> list:
    """What the safe runtime held back in a run, as warnings (empty on a nominal run).

    A simulation injects no faulty sample, so any invalid sample means the loop
    itself produced measurements the guard refused (a torque beyond
    ``max_measurement_nm``, a stuck sensor), and a command at its limit on more
    than :data:`LIMITED_SHARE` of the samples means the loop saturates. Either
    is how an unstable loop shows when the runtime holds it (a limit cycle at
    the command limit, or a fault cycle) instead of letting it diverge; the
    run's ``diverged`` keeps its definition (|y_true| > ``max_measurement_nm``
    or a non-finite state).

    Examples
    --------
    >>> r = SimulationResult(np.zeros((0, 0)), 1e-4, "imc", None, wall_s=1.0,
    ...                      samples=1000, faults={"invalid_samples": 0, "fault_entries": 0,
    ...                      "limited_commands": 1000, "supervisor_trips": 0})
    >>> runtime_warnings(r)[0][:44]
    'the command was at its limit on 100 % of the'
    """
    f = result.faults
    out = []
    n = max(int(result.samples), 1)
    if f.get("invalid_samples", 0) or f.get("fault_entries", 0):
        out.append(f"the guard refused {f['invalid_samples']} samples and entered fault "
                   f"{f['fault_entries']} times: the loop produced measurements it cannot trust "
                   f"(an unstable loop held in a fault cycle?)")
    limited = f.get("limited_commands", 0)
    if limited > LIMITED_SHARE * n:
        out.append(f"the command was at its limit on {100 * limited / n:.0f} % of the samples "
                   f"({limited} of {n}): the loop saturates (an unstable loop held at the "
                   f"command limit?)")
    return out
