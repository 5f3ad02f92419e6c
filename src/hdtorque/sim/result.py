"""Results of a closed-loop simulation."""

from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["SimulationResult"]


@dataclasses.dataclass(frozen=True, eq=False)
class SimulationResult:
    """One closed-loop run: sampled signals and what the controller learned.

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
    """

    t: np.ndarray
    q_m: np.ndarray
    speed: np.ndarray
    r: np.ndarray
    y: np.ndarray
    u: np.ndarray
    u_ff: np.ndarray
    d_hat: np.ndarray
    y_true: np.ndarray
    load_speed: np.ndarray
    weights: np.ndarray
    dt: float
    controller: str
    diverged_at: int | None
    wall_s: float

    @property
    def e(self) -> np.ndarray:
        """Tracking error e = r - y, Nm."""
        return self.r - self.y

    @property
    def diverged(self) -> bool:
        """True when the run stopped on divergence."""
        return self.diverged_at is not None

    @property
    def sim_time_s(self) -> float:
        """Simulated time, s."""
        return float(self.t.size * self.dt)

    @property
    def real_time_factor(self) -> float:
        """Simulated time over wall-clock time."""
        return self.sim_time_s / self.wall_s if self.wall_s > 0 else float("inf")

    def to_dict(self, *, signals: bool = False) -> dict:
        """Plain-JSON summary; ``signals=True`` adds the sampled arrays."""
        d = {"controller": self.controller, "dt": self.dt, "samples": int(self.t.size),
             "diverged": self.diverged, "sim_time_s": self.sim_time_s, "wall_s": self.wall_s,
             "real_time_factor": self.real_time_factor}
        if signals:
            for f in ("t", "q_m", "speed", "r", "y", "u", "u_ff", "d_hat"):
                d[f] = getattr(self, f).tolist()
        return d
