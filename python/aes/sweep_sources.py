"""The base scenarios of a sweep (issue #14 item 2): one scenario, or the
test points of an OpenSCENARIO ``ParameterValueDistribution`` file (a Euro
NCAP variation file), each a base on which the grid and the random draws
are applied.

:func:`load_sources` reads what ``aes.sweep`` was given. A variation file is
expanded (:func:`aes.openscenario.expand_variation`) and every test point is
imported here, in the driver's process, once: the sweep then ships the
:class:`aes.Scenario` values (they pickle) to the workers, which need
neither the user's files nor the importer, and a point is imported once
however many grid points and samples run on it. A point whose base scenario
the importer refuses is kept with its refusal: its runs are rows with
``error`` set (a failed run is a row, issue #14 item 6); a malformed
variation file raises :class:`aes.openscenario.OpenScenarioError` (a
``ValueError``) before anything runs.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from aes._core import Scenario
from aes.simulation import load_scenario

__all__ = ["OSC_PREFIX", "VARIATION_COLUMNS", "SweepBase", "Sources", "load_sources", "osc_value_text"]

#: Prefix of the columns holding a test point's OpenSCENARIO parameters
#: (``osc.Ego_speed_kph``): no scenario field path starts with it.
OSC_PREFIX = "osc."
#: The columns a variation sweep's rows start with, after ``run`` and ``seed``:
#: the test point's index in :func:`~aes.openscenario.expand_variation`'s
#: list, and its base scenario file.
VARIATION_COLUMNS = ("variation_point", "scenario_file")

_INT = re.compile(r"[+-]?[0-9]+")


@dataclass(frozen=True)
class SweepBase:
    """One base of a sweep: its scenario (None when it could not be built),
    the columns it gives its rows, and why it could not be built."""

    scenario: Scenario | None
    columns: dict[str, Any] = field(default_factory=dict)
    error: str | None = None


@dataclass(frozen=True)
class Sources:
    """What a sweep runs on: its bases (in order, the slowest index of the
    runs), a label for the progress bar, and the journal's record of them."""

    bases: tuple[SweepBase, ...]
    label: str
    describe: dict[str, Any]


def load_sources(source: str | os.PathLike[str] | Scenario) -> Sources:
    """The bases of ``source``: a catalog name, a ``.toml`` file or a
    :class:`Scenario` (one base); an OpenSCENARIO ``.xosc`` file, either a
    variation file (one base per test point) or a base scenario (one base,
    its parameters at their declared values)."""
    if isinstance(source, (str, os.PathLike)) and os.fspath(source).lower().endswith(".xosc"):
        return _load_xosc(os.fspath(source))
    sc = load_scenario(source)
    return Sources((SweepBase(sc),), sc.name, {"scenario": sc.toml})


def _load_xosc(path: str) -> Sources:
    from aes.openscenario import expand_variation, import_scenario
    from aes.openscenario.xosc import parse_xml

    full = os.path.abspath(path)
    root = parse_xml(full).getroot()  # OpenScenarioError naming the file when it cannot be read
    if root.find("ParameterValueDistribution") is None:
        sc = import_scenario(full).scenario()
        return Sources((SweepBase(sc),), sc.name, {"scenario": sc.toml})
    points = expand_variation(full)
    name = os.path.basename(full)
    typed = _typed_parameters([p.parameters for p in points])
    bases = []
    for k, point in enumerate(points):
        columns: dict[str, Any] = {"variation_point": k, "scenario_file": point.scenario_file}
        columns.update({OSC_PREFIX + n: typed[n][k] for n in typed})
        try:
            bases.append(SweepBase(import_scenario(point.scenario_file, point.parameters).scenario(), columns))
        except (ValueError, OSError) as err:  # the importer's refusal (OpenScenarioError, InputError)
            why = " ".join(str(err).split())
            bases.append(SweepBase(None, columns, f"{type(err).__name__}: test point {k} of {name}: {why}"))
    digest = hashlib.sha256(
        json.dumps(
            [[p.parameters, b.scenario.toml if b.scenario is not None else b.error] for p, b in zip(points, bases)],
            sort_keys=True,
        ).encode()
    ).hexdigest()
    describe = {
        "scenario": None,
        "variation": {"file": full, "points": len(points), "digest": digest},
    }
    return Sources(tuple(bases), name, describe)


def _typed_parameters(points: Sequence[dict[str, str]]) -> dict[str, list[Any]]:
    """Parameter name → its value at every point, typed per parameter over
    all points (so that a column has one type): ``int`` when every value is
    an integer literal, ``float`` when every value is a finite number, the
    text otherwise (``Sunny``, ``true``). A point without the parameter (a
    value set that does not assign it) has None."""
    names: dict[str, None] = {}
    for p in points:
        names.update(dict.fromkeys(p))
    out: dict[str, list[Any]] = {}
    for n in names:
        raw = [p.get(n) for p in points]
        given = [v.strip() for v in raw if v is not None]
        if given and all(_INT.fullmatch(v) for v in given):
            out[n] = [None if v is None else int(v) for v in raw]
        elif given and all(_finite(v) for v in given):
            out[n] = [None if v is None else float(v) for v in raw]
        else:
            out[n] = list(raw)
    return out


def _finite(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def osc_value_text(value: Any) -> str:
    """An ``osc.`` column's value as an OpenSCENARIO parameter value
    (``aes simulate BASE.xosc --param NAME=VALUE``): integers without a
    decimal point, other floats in their shortest exact form."""
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return repr(value) if isinstance(value, float) else str(value)
