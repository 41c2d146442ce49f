"""ASAM OpenSCENARIO XML / OpenDRIVE import (Euro NCAP scenarios).

* :func:`import_scenario` -- a base scenario with parameters -> the
  simulator's scenario (:class:`ImportedScenario`; ``.scenario()`` is an
  :class:`aes.Scenario`, ``.toml()`` its TOML document).
* :func:`expand_variation` -- a ``ParameterValueDistribution`` file -> its
  test points.
* :mod:`aes.openscenario.expression` -- the ``${...}`` expression language.

Refusals raise :class:`OpenScenarioError` (a ``ValueError``) naming the file,
line and element or parameter.
"""

from aes.openscenario.expression import ExpressionError, evaluate, evaluate_expression
from aes.openscenario.parameters import OpenScenarioError
from aes.openscenario.variation import TestPoint, expand_variation
from aes.openscenario.xosc import ImportedScenario, import_scenario

__all__ = [
    "ExpressionError",
    "ImportedScenario",
    "OpenScenarioError",
    "TestPoint",
    "evaluate",
    "evaluate_expression",
    "expand_variation",
    "import_scenario",
]
