"""Reversals of the fault-injection bench, the reversal model against the mirror.

For each kind and speed: the first reversal (``faults.run_fault``, 12 revolutions of
warm-up) and a second one (``faults.run_second_reversal``, ``--second`` revolutions
before / between), with the reversal model (``controllers/reversal_model.py``) and
without it (the program's ``NREV`` set to 0: the other direction's store starts as
the mirror of this one). Prints the rms ratio of the second revolution after the
reversal to the one before and the weights' change, as the tests check them.

Usage::

    PYTHONPATH=src python benchmarks/reversal.py --kinds dob-rlc-memory,dob-rlc-pc \
        --speeds 8,11.4,20,30 --second 60/60
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "controllers"))

import faults  # noqa: E402

from hdtorque.controllers import layout  # noqa: E402
from hdtorque.controllers.program import Controller  # noqa: E402

_MIRROR = {"on": False}
_INIT = Controller.__init__


def _init(self, program):
    if _MIRROR["on"]:  # the program without its reversal model
        ints = program.ints.copy()
        ints[layout.I_NREV] = 0
        ints[layout.I_NRORD] = 0
        program = dataclasses.replace(program, ints=ints)
    _INIT(self, program)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kinds", default="dob-rlc-memory,dob-rlc-pc,rlc-error,dob-afc,dob-rlc")
    ap.add_argument("--speeds", default="8,11.4,20,30")
    ap.add_argument("--second", default="60/60", help="revolutions before / between")
    args = ap.parse_args()
    Controller.__init__ = _init
    reversal = next(f for f in faults.FAULTS if f.name == "reversal")
    warm, between = (int(x) for x in args.second.split("/"))
    for name in args.kinds.split(","):
        for v in (float(x) for x in args.speeds.split(",")):
            for mirror in (True, False):
                _MIRROR["on"] = mirror
                o = faults.run_fault(name, reversal, warm_revolutions=12, speed_rps=v)
                b, a, moved = faults.run_second_reversal(name, warm_revolutions=warm,
                                                         between_revolutions=between,
                                                         speed_rps=v)
                print(f"{name:15s} {v:5.1f} {'mirror' if mirror else 'model':6s} first "
                      f"{o.rms_after / o.rms_before:6.2f}x {o.weight_change:6.1%} "
                      f"({o.rms_before:.4f} -> {o.rms_after:.4f} Nm)  second {args.second} "
                      f"{a / b:6.2f}x {moved:6.1%} ({b:.4f} -> {a:.4f} Nm)", flush=True)


if __name__ == "__main__":
    main()
