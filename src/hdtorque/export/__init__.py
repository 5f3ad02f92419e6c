"""Deploy a designed controller: a generated C99 library and an FMI 3.0 co-simulation FMU.

* :func:`c_sources` / :func:`write_c`: ``hdtorque export c`` (:mod:`.c_code`);
* :func:`build_fmu`: ``hdtorque export fmu`` (:mod:`.fmu`);
* :func:`.build.compile_shared`: compile an export into a shared library (tests, FMU binary).
"""

from .c_code import ANGLES, PRECISIONS, c_sources, write_c
from .fmu import build_fmu
from .layout_c import layout_declarations

__all__ = ["ANGLES", "PRECISIONS", "c_sources", "write_c", "build_fmu", "layout_declarations"]
