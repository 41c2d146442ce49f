"""Closed-loop simulation from Python (paper §V): the product's main job.

``aes.simulate(...)`` runs a scenario with the AES in the loop (the Rust
core's :class:`aes.Aes` on the double-track plant of ``aes-sim``, the GIL
released) and, by default, the same scenario with the AEB-only baseline::

    import aes

    result = aes.simulate("vru-crossing")
    result.summary["collision"]          # False: the AES evades
    result.baseline.summary["collision"]  # True: AEB alone cannot stop
    t, d = result.series["time_s"], result.series["ego.d_m"]
    result.metrics()                      # the figures of `aes simulate --json`

Scenarios come from the built-in catalog (:func:`scenarios`) or from TOML
files (``docs/scenarios.md``); :func:`load_scenario` accepts either. Errors in
a scenario raise :class:`aes.InputError` (a ``ValueError``) naming the field
as the TOML spells it (``ego.speed_mps``) and the file.

Channels (``result.series``; one row per controller cycle plus the final
state; units in the names): ``time_s``; the ego ``ego.x_m``, ``ego.y_m``,
``ego.yaw_rad`` (world frame = road-aligned frame at s = 0), ``ego.s_m``,
``ego.d_m`` (Frenet), speeds, yaw rate, accelerations; ``steer.*`` (request,
actual, driver; road-wheel angles, rad); ``brake.<wheel>.*_nm``;
``target<i>.true.*`` and ``target<i>.seen.*`` (seen: vehicle frame at that
row, NaN while not seen); the AES status ``status.aes.*`` (``state`` coded
as in :data:`STATE_NAMES`, ``ttc_s``, ``tte_s``, ``lateral_error_m``,
``heading_error_rad``, ``replanned``, ...) and ``status.monitor.ttc_s``, the
time to collision of the ego's current motion at every cycle (the AES
itself reports TTC only while it plans, ∞ during regulation).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aes._core import Path, Scenario, SimulationRun, Vehicle, run_scenario, scenario_catalog

__all__ = [
    "DEFAULT_SCENARIO",
    "MODES",
    "STATE_NAMES",
    "PlanSnapshot",
    "SeriesTable",
    "SimulationResult",
    "load_scenario",
    "scenarios",
    "simulate",
    "simulate_modes",
]

#: The paper's simulation study (§V), run when no scenario is given.
DEFAULT_SCENARIO = "vru-crossing"
#: The control modes of the paper's experiments.
MODES = ("steering", "braking", "combined")
#: Codes of the ``status.aes.state`` channel: code → the core's state word
#: (the code is the word's index in ``SimulationRun.STATE_NAMES``).
STATE_NAMES = dict(enumerate(SimulationRun.STATE_NAMES))
_IN_REGULATION = SimulationRun.STATE_NAMES.index("in_regulation")

_FloatArray = NDArray[np.float64]


def scenarios() -> list[tuple[str, str]]:
    """``[(name, description)]`` of the built-in scenarios, in catalog order."""
    return list(scenario_catalog())


def load_scenario(source: str | os.PathLike[str] | Scenario) -> Scenario:
    """A scenario from a catalog name, a ``.toml`` path or a :class:`Scenario`.

    A ``str`` that names a catalog scenario is that scenario; otherwise it is a
    file when it ends in ``.toml``, contains a path separator or exists.

    Raises:
        InputError: a scenario file with a bad field (``field``, ``path``),
            or an unknown catalog name (field ``scenario``, with the names).
        OSError: a file that cannot be read.
        TypeError: ``source`` of another type.
    """
    if isinstance(source, Scenario):
        return source
    if isinstance(source, os.PathLike):
        return Scenario.from_toml(source)
    if isinstance(source, str):
        names = {name for name, _ in scenario_catalog()}
        if source in names:
            return Scenario.from_catalog(source)
        looks_like_file = (
            source.endswith(".toml") or "/" in source or os.sep in source or os.path.exists(source)
        )
        if looks_like_file:
            return Scenario.from_toml(source)
        return Scenario.from_catalog(source)  # raises InputError listing the names
    raise TypeError(
        "scenario: expected a catalog name, a .toml path or an aes.Scenario, "
        f"got {type(source).__name__}"
    )


class SeriesTable(Mapping[str, _FloatArray]):
    """The logged channels: a read-only mapping channel name → float64 array.

    ``columns`` lists the names in order of appearance; ``rows`` is the length
    of every array; :meth:`at` interpolates a channel in time.
    """

    def __init__(self, columns: list[str], data: dict[str, _FloatArray]) -> None:
        self._columns = list(columns)
        self._data = data
        self._rows = len(next(iter(data.values()))) if data else 0

    @property
    def columns(self) -> list[str]:
        """Channel names in order of appearance."""
        return list(self._columns)

    @property
    def rows(self) -> int:
        """Number of rows."""
        return self._rows

    def __getitem__(self, name: str) -> _FloatArray:
        try:
            return self._data[name]
        except KeyError:
            close = [c for c in self._columns if name.split(".")[-1] in c][:5]
            hint = f" (similar: {', '.join(close)})" if close else ""
            raise KeyError(f"no channel {name!r}{hint}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    def to_dict(self) -> dict[str, _FloatArray]:
        """A new dict channel → array (the arrays are shared and read-only)."""
        return dict(self._data)

    def at(self, name: str, time_s: float) -> float | None:
        """Linear interpolation of ``name`` at ``time_s``; None outside the run."""
        t = self._data["time_s"]
        if not (t[0] <= time_s <= t[-1]):
            return None
        return float(np.interp(time_s, t, self[name]))

    def __repr__(self) -> str:
        return f"SeriesTable(rows={self._rows}, columns={len(self._columns)})"


@dataclass(frozen=True)
class PlanSnapshot:
    """The path set of one planning cycle the AES acted on.

    ``kind`` is ``"trigger"`` (the manoeuvre started with path ``selected``),
    ``"replan"`` (the active path failed; ``selected`` replaced it) or
    ``"abort"`` (the last path set before the AES gave up). Paths are in their
    own frame, the road-aligned frame at the ego's CoG at ``time_s``, whose pose
    in the world is (``frame_x_m``, ``frame_y_m``, ``frame_heading_rad``).
    ``reason[i]`` is ``"ok"``, ``"drivable"`` (leaves the drivable space) or
    ``"collision"``.
    """

    kind: str
    time_s: float
    frame_x_m: float
    frame_y_m: float
    frame_heading_rad: float
    speed_mps: float
    paths: list[Path]
    feasible: list[bool]
    reason: list[str]
    cost: list[float]
    collision_time_s: list[float | None]
    drivable_exit_time_s: list[float | None]
    selected: int | None

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> PlanSnapshot:
        return cls(**{f: d[f] for f in cls.__dataclass_fields__})

    @property
    def selected_path(self) -> Path | None:
        """The path the AES drove from this event, or None."""
        return None if self.selected is None else self.paths[self.selected]

    def world_samples(self, index: int, dt_s: float = 0.02) -> tuple[_FloatArray, _FloatArray, _FloatArray]:
        """Path ``index`` sampled every ``dt_s`` in the world frame: (x, y, heading)."""
        samples = self.paths[index].sample(dt_s)
        c, s = math.cos(self.frame_heading_rad), math.sin(self.frame_heading_rad)
        x = self.frame_x_m + c * samples.x - s * samples.y
        y = self.frame_y_m + s * samples.x + c * samples.y
        return x, y, samples.heading + self.frame_heading_rad


def _finite_or_none(x: float | None) -> float | None:
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class SimulationResult:
    """A closed-loop run (``controller`` ``"aes"``, ``"aeb"`` or ``"none"``)
    and, for the AES, the AEB-only baseline on the same scenario."""

    scenario: Scenario
    controller: str
    series: SeriesTable
    summary: dict[str, Any]
    plans: list[PlanSnapshot] = field(default_factory=list)
    baseline: SimulationResult | None = None
    #: The run's key figures as computed in Rust (``SimulationRun.metrics``).
    run_metrics: dict[str, Any] = field(default_factory=dict, repr=False)

    @classmethod
    def from_run(cls, scenario: Scenario, run: SimulationRun, baseline: SimulationResult | None = None) -> SimulationResult:
        return cls(
            scenario=scenario,
            controller=run.controller,
            series=SeriesTable(run.columns, run.series),
            summary=run.summary,
            plans=[PlanSnapshot.from_dict(p) for p in run.plans],
            baseline=baseline,
            run_metrics=run.metrics,
        )

    # ----------------------------------------------------------- helpers

    @property
    def vehicle(self) -> Vehicle:
        """The ego vehicle of the scenario."""
        return self.scenario.vehicle

    @property
    def time_s(self) -> _FloatArray:
        """The ``time_s`` channel."""
        return self.series["time_s"]

    def activation_index(self) -> int | None:
        """Row of the first cycle at which the controller intervened."""
        if "controller.intervening" not in self.series:
            return None
        hits = np.flatnonzero(self.series["controller.intervening"] > 0.5)
        return int(hits[0]) if hits.size else None

    @property
    def activation_time_s(self) -> float | None:
        """Time of the first intervening cycle, s (None: never)."""
        k = self.activation_index()
        return None if k is None else float(self.time_s[k])

    def regulation_end_time_s(self) -> float | None:
        """Time the AES left InRegulation after activating (None: never
        activated, or still regulating at the end)."""
        k = self.activation_index()
        if k is None or "status.aes.state" not in self.series:
            return None
        state = self.series["status.aes.state"]
        after = np.flatnonzero(state[k:] != _IN_REGULATION)
        # The final row repeats the last request's status: skip it.
        after = after[k + after < len(state) - 1]
        return float(self.time_s[k + after[0]]) if after.size else None

    def lateral_offset_after_s(self, after_s: float) -> float | None:
        """Lateral displacement d(t0 + after) − d(t0) of the CoG, m, where t0
        is the activation (None: never activated or the run ended before)."""
        t0 = self.activation_time_s
        if t0 is None:
            return None
        d0 = self.series.at("ego.d_m", t0)
        d1 = self.series.at("ego.d_m", t0 + after_s)
        return None if d0 is None or d1 is None else d1 - d0

    def seen_world_xy(self, target: int) -> tuple[_FloatArray, _FloatArray]:
        """Where the ego's sensor saw target ``target``, in the world frame (NaN
        while not seen): the vehicle-frame position rotated by the ego pose."""
        x, y, psi = self.series["ego.x_m"], self.series["ego.y_m"], self.series["ego.yaw_rad"]
        sx, sy = self.series[f"target{target}.seen.x_m"], self.series[f"target{target}.seen.y_m"]
        c, s = np.cos(psi), np.sin(psi)
        return x + c * sx - s * sy, y + s * sx + c * sy

    def closest_target(self) -> int | None:
        """Index of the target that came closest, or None without targets."""
        by_target = self.summary["min_distance_by_target_m"]
        if not by_target:
            return None
        labels = list(by_target)
        return int(np.argmin([by_target[label] for label in labels]))

    def pass_side(self, target: int) -> str | None:
        """Side on which the ego passed target ``target``: ``"left"`` when the
        ego's CoG was left of the target (larger Frenet d) at the row where
        its arc length s overtook the target's; None if it never did."""
        ego_s, ego_d = self.series["ego.s_m"], self.series["ego.d_m"]
        tgt_s, tgt_d = self.series[f"target{target}.true.s_m"], self.series[f"target{target}.true.d_m"]
        passed = np.flatnonzero(ego_s >= tgt_s)
        if not passed.size or passed[0] == 0:
            return None
        k = int(passed[0])
        return "left" if ego_d[k] > tgt_d[k] else "right"

    def passed_time_s(self, target: int) -> float | None:
        """First time the ego's rear bumper is past target ``target`` along the
        road (arc length beyond the target's centre plus half its larger
        dimension); None if it never is."""
        spec = self.scenario.targets[target]
        reach = 0.5 * max(float(spec["length_m"]), float(spec["width_m"]))
        rear_s = self.series["ego.s_m"] + self.vehicle.cog_to_rear_bumper_m
        past = np.flatnonzero(rear_s > self.series[f"target{target}.true.s_m"] + reach)
        return float(self.time_s[past[0]]) if past.size else None

    def ttc_infinite_from_s(self) -> float | None:
        """Time from which the monitor TTC stays ∞ to the end of the run
        (after the activation when there was one); None if it never does."""
        if "status.monitor.ttc_s" not in self.series:
            return None
        ttc = self.series["status.monitor.ttc_s"][:-1]  # the final row repeats the last cycle
        t = self.time_s[:-1]
        start = self.activation_index() or 0
        finite = np.flatnonzero(np.isfinite(ttc[start:]))
        if not finite.size:
            return float(t[start]) if start < len(t) else None
        last = start + int(finite[-1])
        return float(t[last + 1]) if last + 1 < len(t) else None

    # ------------------------------------------------------------ tables

    def to_dataframe(self) -> Any:
        """The channels as a ``pandas.DataFrame``: one column per channel
        (``series.columns`` order, units in the names), one row per
        controller cycle plus the final state; NaN where a channel has no
        value. Needs pandas (``pip install pandas``); ImportError otherwise."""
        try:
            import pandas as pd
        except ImportError as err:
            raise ImportError(
                "SimulationResult.to_dataframe needs pandas, which is not installed "
                "(pip install pandas); result.series gives the same channels as numpy arrays"
            ) from err
        return pd.DataFrame({name: np.array(self.series[name]) for name in self.series.columns})

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Writes every channel to ``path`` as CSV (no pandas needed): a
        header of channel names (``series.columns`` order), one row per
        controller cycle plus the final state; floats as ``repr`` (round
        trip exact), NaN as ``nan``, ∞ as ``inf``."""
        columns = self.series.columns
        table = np.column_stack([self.series[c] for c in columns]) if columns else np.empty((0, 0))
        with open(os.fspath(path), "w", encoding="utf-8", newline="") as out:
            out.write(",".join(columns) + "\n")
            for row in table:
                out.write(",".join(repr(float(v)) for v in row) + "\n")

    def dropped_targets(self) -> tuple[int, int]:
        """Sensed objects that did not fit the AES's ``Target.MAX_TARGETS``
        targets: (most in one cycle, cycles with any), from the
        ``status.aes.adapter_dropped`` and ``status.monitor.dropped``
        channels (0, 0 when neither was logged)."""
        per_cycle = np.zeros(self.series.rows)
        for name in ("status.aes.adapter_dropped", "status.monitor.dropped"):
            if name in self.series:
                per_cycle = np.maximum(per_cycle, np.nan_to_num(self.series[name]))
        per_cycle = per_cycle[:-1] if per_cycle.size else per_cycle  # the final row repeats the last cycle
        return int(per_cycle.max(initial=0.0)), int(np.count_nonzero(per_cycle > 0))

    # ----------------------------------------------------------- metrics

    def metrics(self) -> dict[str, Any]:
        """The key figures (the document ``aes simulate --json`` prints):
        JSON types only, ∞ and "not applicable" as None. Computed once, in
        Rust (``aes_sim::metrics``, :attr:`SimulationRun.metrics`); the
        ``aeb_baseline_*`` figures are the baseline run's."""
        if not self.run_metrics:
            raise ValueError("metrics: this result has no run metrics; build it with SimulationResult.from_run")
        m = self.run_metrics
        base = self.baseline
        doc: dict[str, Any] = {"scenario": m["scenario"], "mode": self.scenario.mode, "controller": self.controller}
        doc.update((k, v) for k, v in m.items() if k not in doc)
        b = base.run_metrics if base is not None else None
        doc["aeb_baseline_collision"] = None if b is None else b["collision"]
        doc["aeb_baseline_impact_speed_mps"] = None if b is None else b["impact_speed_mps"]
        doc["aeb_baseline_min_distance_m"] = None if b is None else b["min_distance_m"]
        doc["aeb_baseline_activation_time_s"] = (
            None if base is None else _finite_or_none(base.summary["activation_time_s"])
        )
        most, cycles = self.dropped_targets()
        doc.setdefault("dropped_targets_max", most)
        doc.setdefault("dropped_target_cycles", cycles)
        return doc

    def __repr__(self) -> str:
        return (
            f"SimulationResult(scenario={self.scenario.name!r}, mode={self.scenario.mode!r}, "
            f"controller={self.controller!r}, collision={self.summary['collision']}, "
            f"baseline={'yes' if self.baseline is not None else 'no'})"
        )


def simulate(
    scenario: str | os.PathLike[str] | Scenario | None = None,
    *,
    mode: str | None = None,
    baseline: bool = True,
) -> SimulationResult:
    """Runs a scenario with the AES in the loop (and the AEB-only baseline).

    Args:
        scenario: a catalog name (default ``"vru-crossing"``, the paper's
            simulation), a ``.toml`` path or a :class:`Scenario`.
        mode: ``"steering"``, ``"braking"`` or ``"combined"`` to override the
            scenario's ``control_mode``.
        baseline: also run the AEB-only baseline (``result.baseline``).

    Raises:
        InputError: a bad scenario (named field and file) or ``mode``.
        OSError: a scenario file that cannot be read.
    """
    if not isinstance(baseline, bool):
        raise TypeError(f"baseline: expected a bool, got {type(baseline).__name__}")
    sc = load_scenario(DEFAULT_SCENARIO if scenario is None else scenario)
    if mode is not None and mode != sc.mode:
        sc = sc.with_mode(mode)  # type: ignore[arg-type]  # validated by the core
    aeb = SimulationResult.from_run(sc, run_scenario(sc, controller="aeb")) if baseline else None
    return SimulationResult.from_run(sc, run_scenario(sc, controller="aes"), baseline=aeb)


def simulate_modes(
    scenario: str | os.PathLike[str] | Scenario = "lane-change-65-combined",
    *,
    modes: tuple[str, ...] = MODES,
    baseline: bool = False,
) -> dict[str, SimulationResult]:
    """The same scenario run once per control mode (the paper's experiment:
    steering only, braking only, combined); keys are the modes."""
    sc = load_scenario(scenario)
    return {m: simulate(sc, mode=m, baseline=baseline) for m in modes}
