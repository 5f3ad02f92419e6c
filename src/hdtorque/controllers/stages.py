"""Runtime stage flags of a controller kind: what the compiled kernel runs for it.

A kind (:mod:`hdtorque.controllers.kinds`) declares its :class:`Stages`; the
program carries them in its ints (``I_DOB``, ``I_SIGNAL``, ``I_STORE``,
``I_CONTINUOUS``, see :mod:`hdtorque.controllers.schema`) and the kernel
branches on them, never on the kind itself.
"""

from __future__ import annotations

import dataclasses

__all__ = ["Stages", "DOB_NONE", "DOB_OBSERVER", "DOB_IN_LOOP", "SIGNAL_NONE", "SIGNAL_DHAT",
           "SIGNAL_ERROR", "STORE_NONE", "STORE_FOURIER", "STORE_TABLE"]

#: No disturbance observer.
DOB_NONE = 0
#: DOB estimate d_hat = Q_do u_fb - Q_do P_n^-1 y beside the IMC loop, eq. (6).
DOB_OBSERVER = 1
#: A classical DOB inside the real-time loop (refs. [6-9]).
DOB_IN_LOOP = 2

#: Nothing is learned.
SIGNAL_NONE = 0
#: Learned from the DOB estimate d_hat (the paper's scheme).
SIGNAL_DHAT = 1
#: Learned from the tracking error r - y (conventional repetitive control).
SIGNAL_ERROR = 2

#: No learned store.
STORE_NONE = 0
#: cos/sin weights of the learned orders, eqs. (13)-(17).
STORE_FOURIER = 1
#: A table over the motor angle, eqs. (5)-(6).
STORE_TABLE = 2

_DOB = {"none": DOB_NONE, "observer": DOB_OBSERVER, "in-loop": DOB_IN_LOOP}
_SIGNAL = {"none": SIGNAL_NONE, "d_hat": SIGNAL_DHAT, "error": SIGNAL_ERROR}
_STORE = {"none": STORE_NONE, "fourier": STORE_FOURIER, "table": STORE_TABLE}


@dataclasses.dataclass(frozen=True, kw_only=True)
class Stages:
    """What a controller kind runs, sample by sample and revolution by revolution.

    Attributes
    ----------
    dob : {"none", "observer", "in-loop"}
        The disturbance observer: absent, beside the IMC loop giving d_hat
        (eq. (6)), or inside the real-time loop.
    learns_from : {"none", "d_hat", "error"}
        The signal the learner integrates over the motor angle.
    store : {"none", "fourier", "table"}
        Where the learned feedforward lives: cos/sin weights of given orders
        or a table over one motor revolution.
    continuous : bool
        Fourier weights adapted every sample (adaptive feedforward
        cancellation) instead of once per complete revolution.
    speed_map : bool
        A speed-indexed map of the learned weights (read on speed jumps).
    schedule : bool
        Weights scheduled on speed and torque (:mod:`.schedule_kernel`).
    """

    dob: str = "observer"
    learns_from: str = "d_hat"
    store: str = "fourier"
    continuous: bool = False
    speed_map: bool = False
    schedule: bool = False

    def __post_init__(self):
        for name, table in (("dob", _DOB), ("learns_from", _SIGNAL), ("store", _STORE)):
            value = getattr(self, name)
            if value not in table:
                raise ValueError(f"{name} must be one of {', '.join(table)}, got {value!r}")
        if (self.store == "none") != (self.learns_from == "none"):
            raise ValueError("store and learns_from must both be 'none' or neither, got "
                             f"{self.store!r} and {self.learns_from!r}")
        if self.learns_from == "d_hat" and self.dob != "observer":
            raise ValueError(f"learning from d_hat needs dob = 'observer', got {self.dob!r}")
        if (self.continuous or self.speed_map or self.schedule) and self.store != "fourier":
            raise ValueError("continuous, speed_map and schedule need store = 'fourier'")

    @property
    def learns(self) -> bool:
        """True when the kind learns a feedforward."""
        return self.store != "none"

    @property
    def revolution_learner(self) -> bool:
        """True when the learning is updated once per complete motor revolution."""
        return self.learns and not self.continuous

    @property
    def per_direction(self) -> bool:
        """True when the learned store is kept per direction of rotation: a table, Fourier
        weights updated per revolution whose map or schedule follows the signed speed
        (``DIRW``, ``dob-rlc-pc``) and weights adapted every sample (``dob-afc``: their mean
        over a revolution)."""
        return self.store == "table" or self.continuous or (
            self.revolution_learner and (self.speed_map or self.schedule))

    def flags(self) -> dict:
        """The ints entries (names of :mod:`.schema`) these stages set."""
        return {"DOB": _DOB[self.dob], "SIGNAL": _SIGNAL[self.learns_from],
                "STORE": _STORE[self.store], "CONTINUOUS": int(self.continuous),
                "DIRW": int(self.store == "fourier" and self.per_direction)}
