"""What a sweep runs: swept keys, their grid and samples, and the numbered cases.

A sweep is the Cartesian product of a grid (``--vary KEY=LO:HI:N``) and ``n``
Monte-Carlo samples (``--sample KEY=uniform:LO:HI`` or ``KEY=normal:MEAN:SD``).
Case ``c`` is grid point ``c % n_grid`` of sample ``c // n_grid``; a sample's
values depend only on ``(seed, sample index, key)``, so a larger ``n`` keeps
every case of a smaller one (the sweep is extended) and a resumed sweep
recognizes what it has done.

Each case is a ``hdtorque simulate`` run: its ``--set`` items are the sweep's
own ``--set`` items followed by the case's values (and, unless ``plant.seed``
is swept or set, ``plant.seed`` = the configured seed + the case number, so
every plant gets its own sensor noise).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
import zlib
from pathlib import Path

import numpy as np

from ..errors import ConfigError

__all__ = ["Axis", "Draw", "SweepSpec", "Case", "MAX_CASES", "DISTRIBUTIONS", "SWEPT_SECTIONS",
           "parse_vary_item", "parse_sample_item", "key_type", "IMC"]

#: Largest number of cases a sweep may have (grid points x samples).
MAX_CASES = 100_000
#: Sampling distributions of ``--sample``.
DISTRIBUTIONS = ("uniform", "normal")
#: Configuration sections whose keys may be swept.
SWEPT_SECTIONS = ("plant", "scenario", "controller")
#: The reference controller of every sweep: each learning row is compared with it.
IMC = "imc"


@functools.cache
def key_type(key: str) -> type:
    """``float`` or ``int``: the type of a sweepable ``section.key``.

    Raises
    ------
    ConfigError
        The key is not ``plant.``, ``scenario.`` or ``controller.``, is unknown,
        or is not a number (lists, strings and booleans cannot be swept).

    Examples
    --------
    >>> key_type("plant.stiffness_scale"), key_type("scenario.revolutions")
    (<class 'float'>, <class 'int'>)
    >>> key_type("controller.orders")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.ConfigError: controller.orders is a list, not a number: only numeric keys ...
    """
    from ..config import Config

    section, sep, name = key.partition(".")
    if not sep or section not in SWEPT_SECTIONS:
        raise ConfigError(f"swept key must be plant.KEY, scenario.KEY or controller.KEY, "
                          f"got {key!r}")
    cls = type(getattr(Config(), section))
    fields = {f.name: f for f in dataclasses.fields(cls)}
    if name not in fields:
        raise ConfigError(f"unknown key {key} (known: {', '.join(fields)})")
    default = fields[name].default
    if isinstance(default, bool):
        raise ConfigError(f"{key} is true/false, not a number: only numeric keys can be swept")
    if isinstance(default, int):
        return int
    if isinstance(default, float):
        return float
    kind = "a list" if isinstance(default, tuple) else "a string"
    raise ConfigError(f"{key} is {kind}, not a number: only numeric keys can be swept")


@dataclasses.dataclass(frozen=True)
class Axis:
    """One grid axis: ``n`` values from ``lo`` to ``hi`` (``--vary KEY=LO:HI:N``)."""

    key: str
    lo: float
    hi: float
    n: int

    def __post_init__(self):
        kind = key_type(self.key)
        if not (math.isfinite(self.lo) and math.isfinite(self.hi)):
            raise ConfigError(f"--vary {self.key} needs finite LO and HI, got {self.lo}:{self.hi}")
        if isinstance(self.n, bool) or int(self.n) != self.n or self.n < 1:
            raise ConfigError(f"--vary {self.key} N must be an integer >= 1, got {self.n!r}")
        if self.n == 1 and self.lo != self.hi:
            raise ConfigError(f"--vary {self.key} with N = 1 needs LO == HI, "
                              f"got {self.lo}:{self.hi}")
        if kind is int and any(not float(v).is_integer() for v in self._raw()):
            raise ConfigError(f"--vary {self.key} is an integer key, but {self.lo}:{self.hi}:"
                              f"{self.n} gives non-integer values")

    def _raw(self) -> np.ndarray:
        return np.linspace(float(self.lo), float(self.hi), int(self.n))

    def values(self) -> list:
        """The grid values (ints for an integer key)."""
        kind = key_type(self.key)
        return [kind(round(v)) if kind is int else float(v) for v in self._raw()]


@dataclasses.dataclass(frozen=True)
class Draw:
    """One sampled key: ``uniform`` on [a, b] or ``normal`` with mean a and deviation b."""

    key: str
    dist: str
    a: float
    b: float

    def __post_init__(self):
        key_type(self.key)
        if self.dist not in DISTRIBUTIONS:
            raise ConfigError(f"distribution of {self.key} must be one of "
                              f"{', '.join(DISTRIBUTIONS)}, got {self.dist!r}")
        if not (math.isfinite(self.a) and math.isfinite(self.b)):
            raise ConfigError(f"--sample {self.key} needs finite numbers, got {self.a}:{self.b}")
        if self.dist == "uniform" and self.b < self.a:
            raise ConfigError(f"--sample {self.key}=uniform:LO:HI needs HI >= LO, "
                              f"got {self.a}:{self.b}")
        if self.dist == "normal" and self.b < 0:
            raise ConfigError(f"--sample {self.key}=normal:MEAN:SD needs SD >= 0, got {self.b}")

    def value(self, seed: int, index: int):
        """The value of sample ``index``: a function of (seed, index, key) only."""
        tag = zlib.crc32(self.key.encode())
        rng = np.random.default_rng([int(seed), int(index), tag])
        x = rng.uniform(self.a, self.b) if self.dist == "uniform" else rng.normal(self.a, self.b)
        return int(round(x)) if key_type(self.key) is int else float(x)


def parse_vary_item(text: str) -> Axis:
    """``KEY=LO:HI:N`` -> :class:`Axis`.

    Examples
    --------
    >>> parse_vary_item("plant.inertia_scale=0.9:1.1:3").values()
    [0.9, 1.0, 1.1]
    """
    key, sep, rng = text.partition("=")
    parts = rng.split(":")
    try:
        if not sep or len(parts) != 3:
            raise ValueError
        lo, hi, n = float(parts[0]), float(parts[1]), float(parts[2])
    except ValueError:
        raise ConfigError(f"--vary expects KEY=LO:HI:N, got {text!r}") from None
    if not n.is_integer():
        raise ConfigError(f"--vary {key.strip()} N must be an integer >= 1, got {parts[2]!r}")
    return Axis(key.strip(), lo, hi, int(n))


def parse_sample_item(text: str) -> Draw:
    """``KEY=uniform:LO:HI`` or ``KEY=normal:MEAN:SD`` -> :class:`Draw`.

    Examples
    --------
    >>> parse_sample_item("plant.stiffness_scale=normal:1:0.05")
    Draw(key='plant.stiffness_scale', dist='normal', a=1.0, b=0.05)
    """
    key, sep, rest = text.partition("=")
    parts = rest.split(":")
    if not sep or len(parts) != 3:
        raise ConfigError(f"--sample expects KEY=uniform:LO:HI or KEY=normal:MEAN:SD, "
                          f"got {text!r}")
    dist = parts[0].strip()
    if dist not in DISTRIBUTIONS:
        raise ConfigError(f"distribution of {key.strip()} must be one of "
                          f"{', '.join(DISTRIBUTIONS)}, got {dist!r}")
    try:
        a, b = float(parts[1]), float(parts[2])
    except ValueError:
        raise ConfigError(f"--sample expects KEY={dist}:NUMBER:NUMBER, got {text!r}") from None
    return Draw(key.strip(), dist, a, b)


@dataclasses.dataclass(frozen=True)
class Case:
    """One case: its number and the ``--set`` items that make its configuration."""

    index: int
    values: tuple  # ((key, value), ...) of the swept keys
    seed: int | None  # plant.seed given to the case, None when swept or set

    def items(self) -> list[str]:
        """The case's own ``--set`` items (swept values, then the noise seed)."""
        out = [f"{k}={_toml(v)}" for k, v in self.values]
        if self.seed is not None:
            out.append(f"plant.seed={self.seed}")
        return out


def _toml(v) -> str:
    return str(v) if isinstance(v, int) else repr(float(v))


@dataclasses.dataclass(frozen=True)
class SweepSpec:
    """A validated sweep.

    Parameters
    ----------
    scenario : str
        Scenario name (as ``hdtorque simulate SCENARIO``).
    controllers : tuple of str
        Controllers run on every case; IMC is always first (added if missing).
    grid : tuple of Axis
        The Cartesian grid (may be empty).
    samples : tuple of Draw
        Sampled keys (may be empty).
    n : int
        Samples per grid point (with no sampled key: repetitions with new noise seeds).
    seed : int
        Seed of the sampling.
    last : int
        Revolutions averaged at the end of each run.
    overrides : tuple of str
        ``--set`` items applied to every case before its own values.
    config_file : str or None
        ``--config`` file.
    case_timeout : float or None
        Wall-clock seconds one case's simulations (all its controllers' runs)
        may take; a case still running then ends with an ``error`` row per
        remaining controller
        (``--case-timeout``). Not part of the sweep's identity: a resume may
        change it.
    """

    scenario: str
    controllers: tuple
    grid: tuple = ()
    samples: tuple = ()
    n: int = 1
    seed: int = 0
    last: int = 5
    overrides: tuple = ()
    config_file: str | None = None
    case_timeout: float | None = None

    def __post_init__(self):
        from ..config import SCENARIOS, load_config

        if self.scenario not in SCENARIOS:
            raise ConfigError(f"scenario must be one of {', '.join(SCENARIOS)}, "
                              f"got {self.scenario!r}")
        ctrls = [c.strip() for c in self.controllers if c.strip()]
        ctrls = [IMC] + [c for c in dict.fromkeys(ctrls) if c != IMC]
        object.__setattr__(self, "controllers", tuple(ctrls))
        object.__setattr__(self, "grid", tuple(self.grid))
        object.__setattr__(self, "samples", tuple(self.samples))
        object.__setattr__(self, "overrides", tuple(self.overrides))
        for name in ("n", "last", "seed"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | np.integer) or (
                    name != "seed" and v < 1):
                rule = "an integer" if name == "seed" else "an integer >= 1"
                raise ConfigError(f"--{name} must be {rule}, got {v!r}")
        if self.case_timeout is not None:
            t = self.case_timeout
            if isinstance(t, bool) or not isinstance(t, int | float) or not (
                    math.isfinite(t) and t > 0):
                raise ConfigError(f"--case-timeout must be a number of seconds > 0, got {t!r}")
            object.__setattr__(self, "case_timeout", float(t))
        keys = [a.key for a in self.grid] + [d.key for d in self.samples]
        dup = sorted({k for k in keys if keys.count(k) > 1})
        if dup:
            raise ConfigError(f"a key may be swept once, got {', '.join(dup)} more than once")
        both = sorted(k for k in dict.fromkeys(keys) if k in self._set_keys)
        if both:
            raise ConfigError(f"{', '.join(both)} is both swept and set (--set): sweep it or "
                              f"set it, not both")
        if self.cases_total > MAX_CASES:
            raise ConfigError(f"a sweep may have at most {MAX_CASES} cases, got "
                              f"{self.cases_total} ({self.n_grid} grid points x {self.n} samples)")
        # the configuration itself (file, --set, every controller) must be valid
        base = None
        for c in self.controllers:
            base = load_config(self.config_file, [*self.overrides,
                                                  f"scenario.name={json.dumps(self.scenario)}",
                                                  f"controller.name={json.dumps(c)}"])
        object.__setattr__(self, "_base_seed", int(base.plant.seed))
        text = Path(self.config_file).read_text() if self.config_file else ""
        object.__setattr__(self, "_config_text", text)
        object.__setattr__(self, "_seed_free", self._seed_is_free(text))

    @property
    def keys(self) -> tuple:
        """The swept keys, grid first, in the order given."""
        return tuple(a.key for a in self.grid) + tuple(d.key for d in self.samples)

    @property
    def n_grid(self) -> int:
        """Number of grid points (1 without a grid)."""
        return math.prod(a.n for a in self.grid)

    @property
    def cases_total(self) -> int:
        """Grid points x samples."""
        return self.n_grid * self.n

    @property
    def seed_is_free(self) -> bool:
        """True when each case gets ``plant.seed`` + its number (seed neither swept nor set)."""
        return self._seed_free

    @property
    def _set_keys(self) -> set:
        """The ``section.key`` of each ``--set`` item."""
        from ..config import parse_override

        return {f"{section}.{key}" for section, key, _ in map(parse_override, self.overrides)}

    @property
    def config_text(self) -> str:
        """The ``--config`` file's text as read when the sweep was made (shipped to workers)."""
        return self._config_text

    def _seed_is_free(self, text: str) -> bool:
        import tomllib

        if "plant.seed" in self.keys or "plant.seed" in self._set_keys:
            return False
        return not (text and "seed" in tomllib.loads(text).get("plant", {}))

    def case(self, index: int) -> Case:
        """Case number ``index`` (0 <= index < cases_total)."""
        return self.cases([index])[0]

    def cases(self, indices=None) -> list[Case]:
        """The cases (all, or those of ``indices``)."""
        free = self.seed_is_free
        grid_values = [a.values() for a in self.grid]
        out = []
        for i in (range(self.cases_total) if indices is None else indices):
            g, s = i % self.n_grid, i // self.n_grid
            values = []
            rest = g
            for a, vals in zip(reversed(self.grid), reversed(grid_values), strict=True):
                rest, j = divmod(rest, a.n)
                values.append((a.key, vals[j]))
            values.reverse()
            values += [(d.key, d.value(self.seed, s)) for d in self.samples]
            out.append(Case(i, tuple(values), self._base_seed + i if free else None))
        return out

    def set_items(self, case: Case, controller: str) -> list[str]:
        """Every ``--set`` item of one run, in the order ``hdtorque simulate`` applies them."""
        return [*self.overrides, *case.items(), f"scenario.name={json.dumps(self.scenario)}",
                f"controller.name={json.dumps(controller)}"]

    def command(self, case: Case, controller: str) -> str:
        """The ``hdtorque simulate`` line that reproduces one row."""
        parts = ["hdtorque", "simulate", self.scenario, "-c", controller]
        if self.config_file:
            parts += ["--config", self.config_file]
        for item in [*self.overrides, *case.items()]:
            parts += ["--set", _quote(item)]
        return " ".join(parts)

    def identity(self) -> dict:
        """What makes two sweeps the same (everything but ``n``): stored beside the results."""
        cfg_hash = (hashlib.sha256(self._config_text.encode()).hexdigest()
                    if self.config_file else None)
        return {"scenario": self.scenario, "controllers": list(self.controllers),
                "grid": [[a.key, a.lo, a.hi, a.n] for a in self.grid],
                "samples": [[d.key, d.dist, d.a, d.b] for d in self.samples],
                "seed": int(self.seed), "last": self.last, "overrides": list(self.overrides),
                "config_file_sha256": cfg_hash}


def _quote(item: str) -> str:
    import shlex

    return shlex.quote(item)
