"""IMC, DOB and learning controllers: parameters, designs, runtime."""

from .. import _numba_cache  # noqa: F401  (first: drops a stale kernel cache, see there)
from . import registry
from .design import ControllerDesign, design_controller
from .dob import DobDesign, design_dob
from .imc import DEFAULT_WC, ImcDesign, ImcParams, check_invertible, design_imc
from .program import Controller, ControllerProgram, build_program
from .settings import CONTROLLER_NAMES, ControllerSettings
from .stages import Stages

__all__ = ["DEFAULT_WC", "ImcParams", "ImcDesign", "design_imc", "check_invertible",
           "Controller", "ControllerProgram", "build_program", "ControllerSettings",
           "CONTROLLER_NAMES", "ControllerDesign", "design_controller", "DobDesign",
           "design_dob", "Stages", "registry"]
