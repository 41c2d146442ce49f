"""A small Euro NCAP-style variation file for the sweep tests
(tests/test_sweep_variation.py, tests/test_sweep_distributed.py): the
shipped CCRs base scenario at a few points, two of which the importer
refuses."""

from __future__ import annotations

import os
from pathlib import Path

from aes.openscenario import ncap

NCAP = os.path.join(ncap.DATA_DIR, "OpenSCENARIO", "NCAP")
CCRS_BASE = os.path.join(NCAP, "CA-FC_2026", "CCRs.xosc")
CCFHOS_2023 = os.path.join(NCAP, "AEB_C2C_2023", "Variations", "NCAP_AEB_C2C_CCFhos_Variation_2023.xosc")

#: Impact location (slowest axis) x (ego speed, target) sets; the unicycle
#: is not in the Vehicles catalog: the importer refuses points 2 and 5.
AXES = """
      <DeterministicSingleParameterDistribution parameterName="ImpactLocation">
        <DistributionSet><Element value="100"/><Element value="50"/></DistributionSet>
      </DeterministicSingleParameterDistribution>
      <DeterministicMultiParameterDistribution>
        <ValueSetDistribution>
          <ParameterValueSet>
            <ParameterAssignment parameterRef="Ego_speed_kph" value="20"/>
            <ParameterAssignment parameterRef="Target_catalogEntry" value="NCAP_GlobalVehicleTarget"/>
          </ParameterValueSet>
          <ParameterValueSet>
            <ParameterAssignment parameterRef="Ego_speed_kph" value="40"/>
            <ParameterAssignment parameterRef="Target_catalogEntry" value="NCAP_GlobalVehicleTarget"/>
          </ParameterValueSet>
          <ParameterValueSet>
            <ParameterAssignment parameterRef="Ego_speed_kph" value="30.5"/>
            <ParameterAssignment parameterRef="Target_catalogEntry" value="NCAP_Unicycle"/>
          </ParameterValueSet>
        </ValueSetDistribution>
      </DeterministicMultiParameterDistribution>"""


def write_variation(path: Path, axes: str = AXES, base: str = CCRS_BASE, distribution: str = "Deterministic") -> Path:
    path.write_text(
        f"""<?xml version="1.0" encoding="UTF-8"?>
<OpenSCENARIO>
  <FileHeader revMajor="1" revMinor="3" date="2026-12-17T00:00:00" description="aes sweep test" author="aes"/>
  <ParameterValueDistribution>
    <ScenarioFile filepath="{base}"/>
    <{distribution}>{axes}
    </{distribution}>
  </ParameterValueDistribution>
</OpenSCENARIO>
""",
        encoding="utf-8",
    )
    return path
