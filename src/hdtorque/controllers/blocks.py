"""Where each variable-length block of a controller's state array starts.

After the fixed states (:mod:`hdtorque.controllers.layout`) come, in order:

1. weights ``2M`` and their accumulators ``2M`` (M learned orders, cos/sin);
2. the memory table: values, accumulated signal, accumulated angle and a
   scratch row, ``4 N`` (N cells);
3. the speed map: ``B x 2M`` weights and ``B`` fill flags (B bins);
4. the schedule: speed and torque slopes ``2 x 2M``, last target ``2M`` and the
   slopes' least-squares cross terms ``2 x 2M`` (only when scheduled).

The same functions serve the compiled kernels and :func:`state_size`, so the
offsets are written once.
"""

import numba as nb

from .layout import I_NGRID, I_NMAP, I_NORD, I_SCHED, N_FIXED_STATES

__all__ = ["WEIGHTS", "SCHEDULE_PER_ORDER", "table_offset", "map_offset", "schedule_offset",
           "state_size"]

#: Start of the learned weights.
WEIGHTS = N_FIXED_STATES
#: Length of the schedule block per learned order (:mod:`.schedule_kernel`).
SCHEDULE_PER_ORDER = 10


@nb.njit(cache=True, inline="always")
def table_offset(pi):
    """Start of the memory table."""
    return N_FIXED_STATES + 4 * pi[I_NORD]


@nb.njit(cache=True, inline="always")
def map_offset(pi):
    """Start of the speed map."""
    return N_FIXED_STATES + 4 * pi[I_NORD] + 4 * pi[I_NGRID]


@nb.njit(cache=True, inline="always")
def schedule_offset(pi):
    """Start of the schedule block."""
    return map_offset(pi) + pi[I_NMAP] * (2 * pi[I_NORD] + 1)


def state_size(ints) -> int:
    """Length of the state array of a program with these ints."""
    sched = SCHEDULE_PER_ORDER * ints[I_NORD] if ints[I_SCHED] else 0
    return int(schedule_offset(ints) + sched)
