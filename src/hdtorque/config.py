"""TOML configuration and ``--set section.key=value`` overrides.

One configuration describes a whole experiment: the actuator (``[plant]``),
the controller (``[controller]``), the scenario (``[scenario]``) and the
nominal model the controllers are designed on (``[nominal]``). Defaults live in
the parameter classes; nothing here is global or mutable.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import tomli_w

from . import paper
from ._fields import Documented
from ._fields import documented as _f
from ._validate import finite, nonnegative, positive
from .controllers.settings import ControllerSettings
from .errors import ConfigError, HdtorqueError, ParameterError
from .plant.physical import ActuatorParams

__all__ = ["ScenarioSettings", "NominalSettings", "Config", "load_config", "parse_override",
           "SCENARIOS", "RAMP_SHAPES", "default_config_toml"]

SCENARIOS = ("quasi-constant", "variable-speed", "constant-speed", "speed-steps")
RAMP_SHAPES = ("linear", "s-curve")



@dataclasses.dataclass(frozen=True, kw_only=True)
class ScenarioSettings(Documented):
    """The experiment: which reference, which load, how long (section 3.3)."""

    name: str = _f("quasi-constant", "-", "scenario: " + ", ".join(SCENARIOS))
    initial_speed_rps: float = _f(paper.INITIAL_SPEED_RPS, "rev/s",
                                  "initial motor speed magnitude (paper: 11.4); the motion is "
                                  "negative, q_m decreasing from 0 as in eq. (18)")
    revolutions: int = _f(12, "rev", "quasi-constant and constant-speed: complete motor "
                                     "revolutions to run (speed-steps: see step_revolutions)")
    max_revolutions: int = _f(15, "rev", "variable-speed: stop after this many revolutions "
                                         "at the latest")
    torque_nm: float = _f(0.0, "Nm", "constant-speed: constant torque reference")
    cycles: int = _f(1, "-", "variable-speed: repetitions of eq. (18)'s acceleration and "
                             "deceleration (5 revolutions each after the first)")
    step_speeds_rps: tuple = _f((10.0, 30.0, 10.0), "rev/s",
                                "speed-steps: motor speed magnitudes the dynamometer holds one "
                                "after the other, in the scenario's direction of rotation")
    step_revolutions: int = _f(20, "rev", "speed-steps: motor revolutions of each step, its ramp "
                                          "included (the run is the sum of the steps)")
    step_ramp_s: float = _f(0.2, "s", "speed-steps: duration of the dynamometer's ramp into "
                                      "each step after the first")
    step_ramp_shape: str = _f("s-curve", "-", "speed-steps: the ramp's speed profile, s-curve "
                                             "(a raised-cosine acceleration, zero at both "
                                             "ends: a dynamometer's speed follows its set-point "
                                             "through its own speed loop and inertia, so its "
                                             "jerk is bounded) or linear (a constant "
                                             "acceleration, whose steps hit the drive as "
                                             "torque steps J_m a)")

    def __post_init__(self):
        if self.name not in SCENARIOS:
            raise ParameterError(f"name must be one of {', '.join(SCENARIOS)}, got {self.name!r}")
        nonnegative("initial_speed_rps", self.initial_speed_rps, "rev/s")
        for n in ("revolutions", "max_revolutions", "cycles", "step_revolutions"):
            v = getattr(self, n)
            if isinstance(v, bool) or not float(v).is_integer() or v < 1:
                raise ParameterError(f"{n} must be an integer >= 1, got {v!r}")
        finite("torque_nm", self.torque_nm, "Nm")
        v = self.step_speeds_rps
        if not isinstance(v, tuple | list) or not v or not all(
                isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)
                and x > 0 for x in v):
            raise ParameterError(f"step_speeds_rps must be a non-empty list of speeds > 0 rev/s, "
                                 f"got {list(v) if isinstance(v, tuple) else v!r}")
        object.__setattr__(self, "step_speeds_rps", tuple(float(x) for x in v))
        positive("step_ramp_s", self.step_ramp_s, "s")
        if self.step_ramp_shape not in RAMP_SHAPES:
            raise ParameterError(f"step_ramp_shape must be one of {', '.join(RAMP_SHAPES)}, "
                                 f"got {self.step_ramp_shape!r}")
        try:
            self.speed_steps()
        except ParameterError as exc:
            raise ParameterError(f"step_{exc}") from None

    def speed_steps(self):
        """The :class:`~hdtorque.plant.speed_steps.SpeedSteps` of ``speed-steps`` (negative
        speeds: the scenarios' direction of rotation)."""
        from .plant.speed_steps import SpeedSteps

        return SpeedSteps(speeds_rps=tuple(-v for v in self.step_speeds_rps),
                          revolutions=self.step_revolutions, ramp_s=self.step_ramp_s,
                          smooth=self.step_ramp_shape == "s-curve")



@dataclasses.dataclass(frozen=True, kw_only=True)
class NominalSettings(Documented):
    """The nominal plant P_n every controller is designed on.

    The file is read by :func:`hdtorque.app.scenario.nominal_model`; this
    record only names it.
    """

    model_file: str = _f("", "-", "TOML model from `hdtorque identify --out`; empty: the "
                                  "paper's eq. (1)")


_SECTIONS = {"plant": ActuatorParams, "controller": ControllerSettings,
             "scenario": ScenarioSettings, "nominal": NominalSettings}


@dataclasses.dataclass(frozen=True)
class Config:
    """A complete, validated configuration."""

    plant: ActuatorParams = dataclasses.field(default_factory=ActuatorParams)
    controller: ControllerSettings = dataclasses.field(default_factory=ControllerSettings)
    scenario: ScenarioSettings = dataclasses.field(default_factory=ScenarioSettings)
    nominal: NominalSettings = dataclasses.field(default_factory=NominalSettings)

    def to_dict(self) -> dict:
        """Plain dict of every section and key."""
        return {name: _as_dict(getattr(self, name)) for name in _SECTIONS}

    def replace(self, section: str, **changes) -> Config:
        """A copy with some keys of one section changed (validated)."""
        return dataclasses.replace(self, **{section: _build(section, {
            **_as_dict(getattr(self, section)), **changes})})


def _as_dict(obj) -> dict:
    return {f.name: (list(v) if isinstance(v := getattr(obj, f.name), tuple) else v)
            for f in dataclasses.fields(obj)}


def parse_override(text: str) -> tuple[str, str, object]:
    """Split ``section.key=value``; the value is read as TOML (numbers, lists, strings).

    Examples
    --------
    >>> parse_override("controller.orders=[1, 2]")
    ('controller', 'orders', [1, 2])
    >>> parse_override("scenario.name=variable-speed")
    ('scenario', 'name', 'variable-speed')
    """
    if "=" not in text or "." not in text.split("=", 1)[0]:
        raise ConfigError(f"--set expects section.key=value, got {text!r}")
    key, raw = text.split("=", 1)
    section, name = key.strip().split(".", 1)
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return section, name, value


def _build(section: str, values: dict):
    cls = _SECTIONS[section]
    fields = {f.name: f for f in dataclasses.fields(cls)}
    kwargs = {}
    for key, value in values.items():
        if key not in fields:
            raise ConfigError(f"unknown key {section}.{key} (known: {', '.join(fields)})")
        kwargs[key] = _coerce(section, key, fields[key], value)
    try:
        return cls(**kwargs)
    except ParameterError as exc:  # (a message that names its key in full keeps it)
        msg = str(exc)
        raise ConfigError(msg if msg.startswith(f"{section}.") else f"{section}.{msg}") from None


def _coerce(section, key, field, value):
    default = field.default
    where = f"{section}.{key}"
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"{where} must be true or false, got {value!r}")
        return value
    if isinstance(default, int) and not isinstance(default, bool):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if not isinstance(value, int) or isinstance(value, bool):
            raise ConfigError(f"{where} must be an integer, got {value!r}")
        return value
    if isinstance(default, float):
        if isinstance(value, str) and value.strip().lower() == "nan":
            value = math.nan
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{where} must be a number, got {value!r}")
        return float(value)
    if isinstance(default, tuple):
        if isinstance(value, int | float) and not isinstance(value, bool):
            value = [value]
        if not isinstance(value, list) or not all(
                isinstance(x, int | float) and not isinstance(x, bool) for x in value):
            raise ConfigError(f"{where} must be a list of numbers, got {value!r}")
        return tuple(float(x) for x in value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ConfigError(f"{where} must be a string, got {value!r}")
        return value
    return value


def load_config(path: str | Path | None = None, overrides=()) -> Config:
    """Read a TOML file (optional) and apply ``section.key=value`` overrides.

    Parameters
    ----------
    path : str or Path, optional
        TOML file with any of the sections ``[plant]``, ``[controller]``,
        ``[scenario]``, ``[nominal]``; missing keys keep their defaults.
    overrides : iterable of str
        ``--set`` items, applied after the file.

    Raises
    ------
    ConfigError
        Malformed TOML, unknown section or key, or a value that breaks its rule;
        the message names the key and the value.

    Examples
    --------
    >>> cfg = load_config(overrides=["plant.motor_inertia=0.25", "controller.name=imc"])
    >>> cfg.plant.motor_inertia, cfg.controller.name
    (0.25, 'imc')
    """
    data: dict = {}
    if path is not None:
        p = Path(path)
        try:
            data = tomllib.loads(p.read_text())
        except FileNotFoundError:
            raise ConfigError(f"config file {str(p)!r} does not exist") from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise ConfigError(f"config file {str(p)!r} is not valid TOML: {exc}") from None
        except OSError as exc:
            raise ConfigError(f"config file {str(p)!r} cannot be read: {exc.strerror}") from None
    for section in data:
        if section not in _SECTIONS:
            raise ConfigError(f"unknown section [{section}] (known: {', '.join(_SECTIONS)})")
        if not isinstance(data[section], dict):
            raise ConfigError(f"[{section}] must be a table, got {data[section]!r}")
    for item in overrides:
        section, key, value = parse_override(item)
        if section not in _SECTIONS:
            raise ConfigError(f"unknown section in --set {item!r} (known: {', '.join(_SECTIONS)})")
        data.setdefault(section, {})[key] = value
    try:
        return Config(**{name: _build(name, data.get(name, {})) for name in _SECTIONS})
    except HdtorqueError:
        raise


def default_config_toml() -> str:
    """The complete default configuration as TOML, every key with its unit and meaning."""
    cfg = Config()
    lines = ["# hdtorque configuration: every key, its default, its unit.",
             "# Use with --config FILE.toml; override any key with --set section.key=value.", ""]
    for name, cls in _SECTIONS.items():
        lines.append(f"[{name}]")
        obj = getattr(cfg, name)
        for f in dataclasses.fields(cls):
            unit = f.metadata.get("unit", "")
            doc = f.metadata.get("doc", "")
            lines.append(f"# {doc}" + (f" [{unit}]" if unit and unit != "-" else ""))
            value = getattr(obj, f.name)
            if isinstance(value, tuple):
                value = list(value)
            lines.append(tomli_w.dumps({f.name: value}).strip())
        lines.append("")
    return "\n".join(lines)
