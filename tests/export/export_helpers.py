"""Shared helpers of the export tests: the kinds, the compilers, the default designs."""

from __future__ import annotations

import shutil

from hdtorque.controllers import CONTROLLER_NAMES, ControllerSettings, design_controller

KINDS = tuple(CONTROLLER_NAMES)
COMPILERS = tuple(c for c in ("gcc", "clang") if shutil.which(c))

_programs = {}


def program_of(kind: str):
    """The default design's program of ``kind`` (cached)."""
    if kind not in _programs:
        _programs[kind] = design_controller(ControllerSettings(name=kind)).program()
    return _programs[kind]
