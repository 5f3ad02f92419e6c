"""Generate the C99 library of a controller program (``hdtorque export c``).

The runtime (``hdtorque_controller.c``) is a fixed port of the compiled
kernels; the header carries the layout (:func:`.layout_c.layout_declarations`),
the struct and the API; ``hdtorque_params.c`` the design's frozen arrays.
"""

from __future__ import annotations

import dataclasses
import math
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from .layout_c import layout_declarations

__all__ = ["CSources", "PRECISIONS", "ANGLES", "c_sources", "write_c", "LIBRARY_FILES",
           "RUNTIME_C"]

PRECISIONS = ("double", "float")
ANGLES = ("unwrapped", "wrapped")
#: The library's sources (every ``.c`` of the export but ``example_main.c``).
LIBRARY_FILES = ("hdtorque_controller.c", "hdtorque_params.c")
RUNTIME_C = "hdtorque_controller.c"


@dataclasses.dataclass(frozen=True)
class CSources:
    """The text of every generated file, by file name."""

    files: dict
    precision: str
    angle: str

    def write(self, out: Path) -> list:
        """Write the files into the folder ``out`` (created); returns their paths."""
        out = Path(out)
        paths = []
        try:
            out.mkdir(parents=True, exist_ok=True)
            for name, text in self.files.items():
                p = out / name
                p.write_text(text)
                paths.append(p)
        except OSError as exc:
            raise ParameterError(f"out must be a writable folder, cannot write into "
                                 f"{str(out)!r}: {exc.strerror}") from None
        return paths


def _template(name: str) -> str:
    return resources.files(__package__).joinpath("templates", name).read_text()


def _literal(v: float, precision: str) -> str:
    v = float(v)
    if not math.isfinite(v):
        raise ParameterError(f"every design value must be finite for C, got {v}")
    if precision == "float":
        return repr(float(np.float32(v))) + "f"
    return repr(v)


def _array(values, precision: str, per_line: int = 4) -> str:
    items = [_literal(v, precision) for v in np.ravel(values)]
    lines = [", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line)]
    return "{\n        " + ",\n        ".join(lines) + "\n    }"


def _nested(a, precision: str) -> str:
    a = np.asarray(a)
    if a.ndim == 1:
        return _array(a, precision)
    return "{" + ", ".join(_nested(x, precision) for x in a) + "}"


def _header(program, precision: str, angle: str) -> str:
    decls = "\n".join(d.c() for d in layout_declarations(program))
    real = "float" if precision == "float" else "double"
    return _template("hdtorque_controller.h.in").format(
        name=program.name, real=real, float_flag=int(precision == "float"),
        wrapped_flag=int(angle == "wrapped"), layout=decls,
        integer_orders=int(bool(program.orders) and all(
            float(m).is_integer() and 1 <= m <= 1000 for m in program.orders)),
        dt=_literal(program.dt, "double"),
        angle_doc=(ANGLE_DOC_WRAPPED if angle == "wrapped" else ANGLE_DOC_UNWRAPPED))


ANGLE_DOC_UNWRAPPED = ("q_m is the motor angle in rad, unwrapped (multi-turn), as Python's "
                       "Controller.step takes it.")
ANGLE_DOC_WRAPPED = ("q_m is the motor angle within the current turn, rad, in [0, 2 pi) (any "
                     "value is reduced to it); the runtime counts the turns itself (a "
                     "32-bit modular count), so the angle keeps its resolution over any run "
                     "length. Between two samples the motor must turn less than half a turn.")


def _params(program, precision: str, settings_lines, version: str) -> str:
    A, B, C, D, order = program.bank
    from ..controllers.learned import fingerprint

    hi, lo = fingerprint(program)
    comment = "\n".join(f" *   {line}" for line in settings_lines) or " *   (none given)"
    return _template("hdtorque_params.c.in").format(
        name=program.name, version=version, fingerprint=f"{hi:06x}{lo:06x}",
        settings=comment, precision=precision,
        # the C runtime reads A[f][i][j] = a_ij (the bank stores it by columns)
        A=_nested(A.transpose(0, 2, 1), precision), B=_nested(B, precision),
        C=_nested(C, precision),
        D=_array(D, precision), pf=_array(program.floats, precision),
        s0=_array(program.state0, precision))


def c_sources(program, *, precision: str = "double", angle: str | None = None,
              settings: dict | None = None) -> CSources:
    """Every file of ``hdtorque export c`` for ``program``.

    Parameters
    ----------
    program : ControllerProgram
        The design's program (``design.program()``).
    precision : {"double", "float"}
        Floating-point type of the runtime and of the API.
    angle : {"unwrapped", "wrapped"}, optional
        How ``hdt_step`` takes q_m: the multi-turn angle (default of the double
        build, as Python's ``step``) or the angle within the turn with the turns
        counted inside (default of the float build: a float32 multi-turn angle
        stalls near 6e4 rad).
    settings : dict, optional
        The settings listed in the parameters' comment block.

    Returns
    -------
    CSources

    Examples
    --------
    >>> from hdtorque.controllers import ControllerSettings, design_controller
    >>> src = c_sources(design_controller(ControllerSettings(name="dob-rlc")).program())
    >>> sorted(src.files)[:3]
    ['CMakeLists.txt', 'Makefile', 'README.md']
    >>> "#define HDT_NORD 1" in src.files["hdtorque_controller.h"]
    True
    """
    from .. import __version__

    if precision not in PRECISIONS:
        raise ParameterError(f"precision must be one of {', '.join(PRECISIONS)}, "
                             f"got {precision!r}")
    angle = angle or ("wrapped" if precision == "float" else "unwrapped")
    if angle not in ANGLES:
        raise ParameterError(f"angle must be one of {', '.join(ANGLES)}, got {angle!r}")
    if angle == "wrapped" and any(float(m) != round(float(m)) for m in program.orders):
        raise ParameterError(f"orders must be integers with a wrapped angle, "
                             f"got {program.orders!r}")
    lines = [f"{k} = {v!r}" for k, v in (settings or {}).items()]
    files = {
        "hdtorque_controller.h": _header(program, precision, angle),
        RUNTIME_C: _template(RUNTIME_C),
        "hdtorque_params.c": _params(program, precision, lines, __version__),
        "example_main.c": _template("example_main.c"),
        "CMakeLists.txt": _template("CMakeLists.txt"),
        "Makefile": _template("Makefile.in"),
        "README.md": _template("README.md.in").format(
            name=program.name, precision=precision, angle=angle, dt_us=program.dt * 1e6,
            version=__version__),
    }
    return CSources(files, precision, angle)


def write_c(program, out, **kw) -> list:
    """Write :func:`c_sources` into the folder ``out``; returns the paths."""
    return c_sources(program, **kw).write(Path(out))
