"""The parameter distributions of :func:`aes.sweep` and the ``PATH=SPEC``
parameters of ``aes sweep --param`` (re-exported by :mod:`aes.sweeps`,
where they are documented: ``from aes.sweeps import Uniform`` keeps
working).

A distribution is a frozen dataclass with ``draw(rng)`` for a
``numpy.random.Generator``; :func:`parse_spec` reads the command line's
spelling of grid values and distributions.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from statistics import NormalDist
from typing import Any, Union

import numpy as np

__all__ = ["Choice", "Distribution", "Normal", "TruncatedNormal", "Uniform", "parse_spec"]


# ------------------------------------------------------------ distributions


@dataclass(frozen=True)
class Uniform:
    """Uniform on [low, high)."""

    low: float
    high: float

    def __post_init__(self) -> None:
        _check_finite("low", self.low)
        _check_finite("high", self.high)
        if not self.high > self.low:
            raise ValueError(f"Uniform: high must be > low (got {self.low}, {self.high})")

    def draw(self, rng: np.random.Generator) -> float:
        return float(rng.uniform(self.low, self.high))


@dataclass(frozen=True)
class Normal:
    """Normal with mean ``mean`` and standard deviation ``std`` (> 0)."""

    mean: float
    std: float

    def __post_init__(self) -> None:
        _check_finite("mean", self.mean)
        _check_finite("std", self.std)
        if not self.std > 0:
            raise ValueError(f"Normal: std must be > 0 (got {self.std})")

    def draw(self, rng: np.random.Generator) -> float:
        return float(rng.normal(self.mean, self.std))


@dataclass(frozen=True)
class TruncatedNormal:
    """Normal(mean, std) conditioned on [low, high], drawn by inverting the
    CDF (one uniform draw per value: u ~ U(Φ(a), Φ(b)), x = μ + σ·Φ⁻¹(u))."""

    mean: float
    std: float
    low: float
    high: float

    def __post_init__(self) -> None:
        for name in ("mean", "std", "low", "high"):
            _check_finite(name, getattr(self, name))
        if not self.std > 0:
            raise ValueError(f"TruncatedNormal: std must be > 0 (got {self.std})")
        if not self.high > self.low:
            raise ValueError(f"TruncatedNormal: high must be > low (got {self.low}, {self.high})")
        unit = NormalDist()
        if unit.cdf((self.high - self.mean) / self.std) - unit.cdf((self.low - self.mean) / self.std) < 1e-12:
            raise ValueError("TruncatedNormal: [low, high] lies too far in the tail to sample")

    def draw(self, rng: np.random.Generator) -> float:
        unit = NormalDist()
        a = unit.cdf((self.low - self.mean) / self.std)
        b = unit.cdf((self.high - self.mean) / self.std)
        u = float(rng.uniform(a, b))
        u = min(max(u, math.nextafter(0.0, 1.0)), math.nextafter(1.0, 0.0))
        x = self.mean + self.std * unit.inv_cdf(u)
        return min(max(x, self.low), self.high)


@dataclass(frozen=True)
class Choice:
    """One of ``values``, each equally likely."""

    values: tuple[Any, ...]

    def __init__(self, values: Iterable[Any]) -> None:
        items = tuple(_native(v) for v in values)
        if not items:
            raise ValueError("Choice: give at least one value")
        object.__setattr__(self, "values", items)

    def draw(self, rng: np.random.Generator) -> Any:
        return self.values[int(rng.integers(len(self.values)))]


Distribution = Union[Uniform, Normal, TruncatedNormal, Choice]


def _check_finite(name: str, value: float) -> None:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")


def _native(value: Any) -> Any:
    """NumPy scalars as Python values (so that rows, journals and
    ``Scenario.replace`` see plain bool/int/float/str)."""
    return value.item() if isinstance(value, np.generic) else value


def _spec_to_json(spec: Any) -> Any:
    if isinstance(spec, (Uniform, Normal, TruncatedNormal)):
        return {"distribution": type(spec).__name__, **spec.__dict__}
    if isinstance(spec, Choice):
        return {"distribution": "Choice", "values": list(spec.values)}
    return [_native(v) for v in spec]


# --------------------------------------------------------------- CLI specs


def _value(text: str) -> Any:
    text = text.strip()
    lower = text.lower()
    if lower in ("true", "false"):
        return lower == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def parse_spec(text: str) -> tuple[str, list[Any] | Distribution]:
    """Parses ``PATH=SPEC`` of ``aes sweep --param``: returns the path and
    either grid values (a list) or a distribution.

    SPEC is ``v1,v2,...`` (values: numbers, true/false or words),
    ``start:stop:step`` (start, start+step, ... up to and including stop),
    ``uniform(low,high)``, ``normal(mean,std)``,
    ``truncnormal(mean,std,low,high)`` or ``choice(v1,v2,...)``.

    Raises:
        ValueError: a malformed spec, naming it.
    """
    path, sep, spec = text.partition("=")
    path, spec = path.strip(), spec.strip()
    if not sep or not path or not spec:
        raise ValueError(f"--param: expected PATH=SPEC, got {text!r}")
    where = f"--param {path}"
    if spec.endswith(")") and "(" in spec:
        name, _, args = spec[:-1].partition("(")
        name = name.strip().lower()
        values = [_value(a) for a in args.split(",")] if args.strip() else []
        factories: dict[str, tuple[int | None, Callable[..., Distribution]]] = {
            "uniform": (2, Uniform),
            "normal": (2, Normal),
            "truncnormal": (4, TruncatedNormal),
            "choice": (None, lambda *v: Choice(v)),
        }
        if name not in factories:
            raise ValueError(f"{where}: unknown distribution {name!r} (uniform, normal, truncnormal, choice)")
        arity, make = factories[name]
        if arity is not None and len(values) != arity:
            raise ValueError(f"{where}: {name} takes {arity} numbers, got {len(values)}")
        try:
            return path, make(*values)
        except (TypeError, ValueError) as err:
            raise ValueError(f"{where}: {err}") from None
    if ":" in spec:
        parts = [_value(p) for p in spec.split(":")]
        if len(parts) != 3 or not all(isinstance(p, (int, float)) and not isinstance(p, bool) for p in parts):
            raise ValueError(f"{where}: a range is start:stop:step (numbers), got {spec!r}")
        start, stop, step = parts
        if not step > 0 or stop < start:
            raise ValueError(f"{where}: a range needs step > 0 and stop >= start, got {spec!r}")
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        if count > 1_000_000:
            raise ValueError(f"{where}: the range has {count} values (at most 1e6)")
        ints = all(isinstance(p, int) for p in parts)
        return path, [start + k * step if ints else float(start + k * step) for k in range(count)]
    return path, [_value(v) for v in spec.split(",")]
