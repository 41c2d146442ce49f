"""``ParameterValueDistribution`` files: the test matrix of a base scenario.

Only ``Deterministic`` distributions: each ``DeterministicSingleParameterDistribution``
(a ``DistributionSet`` of elements, or a ``DistributionRange`` with a
``stepWidth`` from ``lowerLimit`` up to and including ``upperLimit``) or
``DeterministicMultiParameterDistribution`` (a ``ValueSetDistribution`` whose
``ParameterValueSet`` s assign several parameters together) is one axis; the
test points are the Cartesian product of the axes, in document order (the
first axis varies slowest). ``Stochastic`` distributions are refused.
"""

from __future__ import annotations

import itertools
import math
import os
from dataclasses import dataclass
from typing import Any

from aes.openscenario.parameters import OpenScenarioError, error_at
from aes.openscenario.xosc import parse_xml

__all__ = ["TestPoint", "expand_variation"]

_SUPPORTED = frozenset(
    """OpenSCENARIO FileHeader License Properties Property ParameterValueDistribution ScenarioFile Deterministic
    DeterministicSingleParameterDistribution DeterministicMultiParameterDistribution DistributionSet Element
    DistributionRange Range ValueSetDistribution ParameterValueSet ParameterAssignment""".split()
)


@dataclass(frozen=True)
class TestPoint:
    """One concrete scenario: the base scenario file and the parameter values."""

    scenario_file: str
    parameters: dict[str, str]

    def label(self, keys: list[str] | None = None) -> str:
        items = self.parameters.items() if keys is None else ((k, self.parameters[k]) for k in keys if k in self.parameters)
        return ", ".join(f"{k}={v}" for k, v in items)


def _range_values(el: Any, path: str) -> list[str]:
    step_raw = el.get("stepWidth")
    rng = el.find("Range")
    if step_raw is None or rng is None:
        raise error_at(el, "needs stepWidth and a <Range>", path)
    try:
        step = float(step_raw)
        lo = float(rng.get("lowerLimit", ""))
        hi = float(rng.get("upperLimit", ""))
    except ValueError:
        raise error_at(el, "stepWidth, lowerLimit and upperLimit must be numbers", path) from None
    if not (step > 0 and math.isfinite(lo) and math.isfinite(hi) and hi >= lo):
        raise error_at(el, f"empty or invalid range [{lo}, {hi}] step {step}", path)
    n = int(math.floor((hi - lo) / step + 1e-9)) + 1
    out = []
    for i in range(n):
        v = lo + i * step
        out.append(str(int(v)) if float(v).is_integer() else repr(v))
    return out


def expand_variation(path: str | os.PathLike[str]) -> list[TestPoint]:
    """The test points of a variation file (each a full parameter set)."""
    p = os.path.abspath(os.fspath(path))
    tree = parse_xml(p)
    root = tree.getroot()
    pvd = root.find("ParameterValueDistribution")
    if pvd is None:
        raise error_at(root, "no <ParameterValueDistribution>: not a variation file", p)
    for node in root.iter():
        if isinstance(node.tag, str) and node.tag not in _SUPPORTED:
            if node.tag == "Stochastic":
                raise error_at(node, "stochastic distributions are not supported (Deterministic only)", p)
            raise error_at(node, "element not supported in a variation file", p)
    sf = pvd.find("ScenarioFile")
    if sf is None or not sf.get("filepath"):
        raise error_at(pvd, "needs a <ScenarioFile filepath=...>", p)
    scenario = os.path.normpath(os.path.join(os.path.dirname(p), sf.get("filepath", "")))
    det = pvd.find("Deterministic")
    if det is None:
        raise error_at(pvd, "needs a <Deterministic> distribution", p)
    axes: list[list[dict[str, str]]] = []
    for d in det:
        if not isinstance(d.tag, str):
            continue
        if d.tag == "DeterministicSingleParameterDistribution":
            name = d.get("parameterName")
            if not name:
                raise error_at(d, "needs parameterName", p)
            kids = [k for k in d if isinstance(k.tag, str)]
            if len(kids) != 1:
                raise error_at(d, "needs exactly one DistributionSet or DistributionRange", p)
            k = kids[0]
            if k.tag == "DistributionSet":
                values = [e.get("value", "") for e in k.findall("Element")]
            else:
                values = _range_values(k, p)
            if not values:
                raise error_at(k, f"no values for {name!r}", p)
            axes.append([{name: v} for v in values])
        elif d.tag == "DeterministicMultiParameterDistribution":
            vsd = d.find("ValueSetDistribution")
            if vsd is None:
                raise error_at(d, "needs a ValueSetDistribution", p)
            sets = []
            for pvs in vsd.findall("ParameterValueSet"):
                sets.append({a.get("parameterRef", ""): a.get("value", "") for a in pvs.findall("ParameterAssignment")})
            if not sets:
                raise error_at(vsd, "no ParameterValueSet", p)
            axes.append(sets)
        else:
            raise error_at(d, "unsupported distribution", p)
    points = []
    for combo in itertools.product(*axes):
        merged: dict[str, str] = {}
        for part in combo:
            for k, v in part.items():
                if k in merged:
                    raise OpenScenarioError(f"parameter {k!r} is assigned by two distributions", path=p)
                merged[k] = v
        points.append(TestPoint(scenario, merged))
    return points



