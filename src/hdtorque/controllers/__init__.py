"""IMC, DOB and learning controllers: parameters, designs, runtime."""

from .imc import DEFAULT_WC, ImcDesign, ImcParams, check_invertible, design_imc
from .program import Controller, ControllerProgram, build_program

__all__ = ["DEFAULT_WC", "ImcParams", "ImcDesign", "design_imc", "check_invertible",
           "Controller", "ControllerProgram", "build_program"]
