"""The compiled core of aes (PyO3 bindings of the Rust crate ``aes-core``).

SI units with the unit in every name; ISO 8855 axes (x forward, y left, z up,
positive yaw to the left). Refused inputs raise :class:`InputError` (a
``ValueError``) whose message starts with the field name; wrong types raise
``TypeError`` naming the argument.
"""

import os
from collections.abc import Iterable, Mapping
from typing import Any, ClassVar, Literal, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str
__all__ = [
    "__version__",
    "InputError",
    "Vehicle",
    "Tuning",
    "Capabilities",
    "ScenarioCapability",
    "capabilities",
    "Path",
    "PathSamples",
    "plan_paths",
    "Target",
    "DrivableSpace",
    "StageCounts",
    "PathEvaluation",
    "evaluate_paths",
    "select_path",
    "obb_intersects",
    "obb_distance",
    "lateral_gains",
    "feedforward",
    "wheel_force_limits",
    "allocate_brakes",
    "trigger_decision",
    "EgoState",
    "StepOutput",
    "Aes",
    "Scenario",
    "SimulationRun",
    "scenario_catalog",
    "run_scenario",
]

_FloatArray = NDArray[np.float64]
_Real = float | int
_PathArg = str | os.PathLike[str]
_BoolArray = NDArray[np.bool_]
_Kind = Literal["pedestrian", "cyclist", "vehicle", "static"]
_Mode = Literal["steering", "braking", "combined"]
_State = Literal["off", "standby", "monitoring", "warning", "in_regulation", "aborted"]
_Trigger = Literal["none", "warning", "regulation", "too_late"]
_Policy = Literal["brake_first", "warn_first", "paper"]
_Intervention = Literal["none", "warning", "braking", "evading", "evading_with_braking"]

class InputError(ValueError):
    """An input was refused: a bad argument, configuration field or TOML file.

    The message starts with the field name (``"mass_kg: must be in [1, 1e5]
    kg"``); for a TOML file it ends with the file and, where known, the line.
    """

    field: str
    """The offending argument or field, as the Python keyword spells it."""
    path: str | None
    """The TOML file involved, or None."""

@final
class Vehicle:
    """Physical parameters of the ego vehicle (SI units, ISO 8855 axes).

    Immutable and validated when built. Every field is a required keyword;
    ``Vehicle.passenger_car()`` is the documented preset and
    ``replace(**changes)`` returns a validated copy.

    Raises:
        TypeError: a missing or unknown keyword, or a value that is not a real
            number (``bool`` is refused).
        InputError: a field that is non-finite, out of range or inconsistent
            (``length_m`` shorter than wheelbase + front overhang, ...).
    """

    def __new__(
        cls,
        *,
        mass_kg: _Real,
        yaw_inertia_kgm2: _Real,
        cog_to_front_axle_m: _Real,
        cog_to_rear_axle_m: _Real,
        cog_height_m: _Real,
        track_width_m: _Real,
        cornering_stiffness_front_n_per_rad: _Real,
        cornering_stiffness_rear_n_per_rad: _Real,
        max_road_wheel_angle_rad: _Real,
        max_road_wheel_rate_radps: _Real,
        steering_ratio: _Real,
        length_m: _Real,
        width_m: _Real,
        front_overhang_m: _Real,
        max_brake_force_per_wheel_n: _Real,
        wheel_radius_m: _Real,
    ) -> Vehicle: ...
    @staticmethod
    def passenger_car() -> Vehicle:
        """A mid-size MPV modelled on the Renault Espace V (the paper's test car)."""
    def replace(
        self,
        *,
        mass_kg: _Real = ...,
        yaw_inertia_kgm2: _Real = ...,
        cog_to_front_axle_m: _Real = ...,
        cog_to_rear_axle_m: _Real = ...,
        cog_height_m: _Real = ...,
        track_width_m: _Real = ...,
        cornering_stiffness_front_n_per_rad: _Real = ...,
        cornering_stiffness_rear_n_per_rad: _Real = ...,
        max_road_wheel_angle_rad: _Real = ...,
        max_road_wheel_rate_radps: _Real = ...,
        steering_ratio: _Real = ...,
        length_m: _Real = ...,
        width_m: _Real = ...,
        front_overhang_m: _Real = ...,
        max_brake_force_per_wheel_n: _Real = ...,
        wheel_radius_m: _Real = ...,
    ) -> Vehicle:
        """A validated copy with the given fields changed."""
    @staticmethod
    def from_toml(path: _PathArg) -> Vehicle:
        """Reads a vehicle from a TOML file that names every field exactly once.

        Raises:
            OSError: the file cannot be read (e.g. ``FileNotFoundError``).
            InputError: TOML syntax, a missing, unknown or mistyped key, or a
                value the core refuses; the message names the field and file.
        """
    def to_toml(self, path: _PathArg) -> None:
        """Writes every field to a TOML file; ``from_toml`` reads it back exactly."""
    def to_dict(self) -> dict[str, float]:
        """The fields as a dict (``Vehicle(**v.to_dict()) == v``)."""
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, object]]: ...
    @property
    def mass_kg(self) -> float:
        """Total mass m, kg."""
    @property
    def yaw_inertia_kgm2(self) -> float:
        """Yaw moment of inertia I_zz about the centre of gravity, kg·m²."""
    @property
    def cog_to_front_axle_m(self) -> float:
        """Distance a from the centre of gravity to the front axle, m."""
    @property
    def cog_to_rear_axle_m(self) -> float:
        """Distance b from the centre of gravity to the rear axle, m."""
    @property
    def cog_height_m(self) -> float:
        """Height h_cog of the centre of gravity above the ground, m."""
    @property
    def track_width_m(self) -> float:
        """Track width w (front and rear), m."""
    @property
    def cornering_stiffness_front_n_per_rad(self) -> float:
        """Front-axle cornering stiffness C_f (both tyres, positive magnitude), N/rad."""
    @property
    def cornering_stiffness_rear_n_per_rad(self) -> float:
        """Rear-axle cornering stiffness C_r (both tyres, positive magnitude), N/rad."""
    @property
    def max_road_wheel_angle_rad(self) -> float:
        """Largest road-wheel steering angle δ_max the AES may command, rad."""
    @property
    def max_road_wheel_rate_radps(self) -> float:
        """Largest road-wheel steering rate of the actuator, rad/s."""
    @property
    def steering_ratio(self) -> float:
        """Steering-wheel angle per road-wheel angle, dimensionless."""
    @property
    def length_m(self) -> float:
        """Body length (bumper to bumper), m."""
    @property
    def width_m(self) -> float:
        """Body width (without mirrors), m."""
    @property
    def front_overhang_m(self) -> float:
        """Front overhang: front axle to front bumper, m."""
    @property
    def max_brake_force_per_wheel_n(self) -> float:
        """Largest brake force one wheel's actuator can apply, N."""
    @property
    def wheel_radius_m(self) -> float:
        """Tyre rolling radius, m."""
    @property
    def wheelbase_m(self) -> float:
        """Wheelbase l = a + b, m."""
    @property
    def rear_overhang_m(self) -> float:
        """Rear overhang: rear axle to rear bumper, m."""
    @property
    def cog_to_front_bumper_m(self) -> float:
        """Front bumper ahead of the centre of gravity, m (> 0)."""
    @property
    def cog_to_rear_bumper_m(self) -> float:
        """Rear bumper relative to the centre of gravity along x, m (< 0)."""
    @property
    def static_front_axle_load_n(self) -> float:
        """Static normal load on the front axle m·g·b/l, N."""
    @property
    def static_rear_axle_load_n(self) -> float:
        """Static normal load on the rear axle m·g·a/l, N."""
    @property
    def understeer_gradient_rad_per_mps2(self) -> float:
        """Understeer gradient K_us = (m/l)·(b/C_f − a/C_r), rad per m/s²."""

@final
class Tuning:
    """Calibration of every block of the AES pipeline.

    Immutable and validated when built. Every keyword is optional and defaults
    to ``Tuning.standard()``; a TOML file, in contrast, must name every field.

    Raises:
        TypeError: an unknown keyword or a value of the wrong type.
        InputError: a field that is out of range or inconsistent.
    """

    def __new__(
        cls,
        *,
        prebrake_time_s: _Real = 0.2,
        use_prebraking: bool = False,
        max_heading_rad: _Real = 0.2,
        max_curvature_rate_per_m_s: _Real = 0.2,
        counter_steer_ratio: _Real = 0.8,
        paths_per_side: int = 10,
        stabilisation_time_s: _Real = 1.0,
        presample_dt_s: _Real = 0.005,
        lateral_margin_m: _Real = 0.1,
        extra_offset: bool = True,
        min_speed_mps: _Real = 2.0,
        lateral_accel_threshold: list[tuple[_Real, _Real]] = [(10.0, 9.0), (20.0, 8.0), (40.0, 6.0)],
        coarse_dt_s: _Real = 0.1,
        fine_dt_s: _Real = 0.01,
        safety_margin_m: _Real = 0.1,
        cost_weight_lateral_accel: _Real = 1.0,
        cost_weight_longitudinal_accel: _Real = 0.5,
        cost_weight_proximity: _Real = 5.0,
        proximity_reference_distance_m: _Real = 1.0,
        tte_factor: _Real = 0.5,
        trigger_margin_s: _Real = 0.1,
        warning_time_s: _Real = 0.6,
        max_target_range_m: _Real = 100.0,
        controller_poles_per_s: tuple[_Real, _Real] = (-4.0, -5.0),
        brake_split_front: _Real = 0.6,
        combined_brake_share: _Real = 0.5,
        intervention_policy: _Policy = "brake_first",
        brake_margin_s: _Real = 0.2,
    ) -> Tuning: ...
    @staticmethod
    def standard() -> Tuning:
        """The default calibration (``Tuning::standard()``, documented in Rust)."""
    def replace(
        self,
        *,
        prebrake_time_s: _Real = ...,
        use_prebraking: bool = ...,
        max_heading_rad: _Real = ...,
        max_curvature_rate_per_m_s: _Real = ...,
        counter_steer_ratio: _Real = ...,
        paths_per_side: int = ...,
        stabilisation_time_s: _Real = ...,
        presample_dt_s: _Real = ...,
        lateral_margin_m: _Real = ...,
        extra_offset: bool = ...,
        min_speed_mps: _Real = ...,
        lateral_accel_threshold: list[tuple[_Real, _Real]] = ...,
        coarse_dt_s: _Real = ...,
        fine_dt_s: _Real = ...,
        safety_margin_m: _Real = ...,
        cost_weight_lateral_accel: _Real = ...,
        cost_weight_longitudinal_accel: _Real = ...,
        cost_weight_proximity: _Real = ...,
        proximity_reference_distance_m: _Real = ...,
        tte_factor: _Real = ...,
        trigger_margin_s: _Real = ...,
        warning_time_s: _Real = ...,
        max_target_range_m: _Real = ...,
        controller_poles_per_s: tuple[_Real, _Real] = ...,
        brake_split_front: _Real = ...,
        combined_brake_share: _Real = ...,
        intervention_policy: _Policy = ...,
        brake_margin_s: _Real = ...,
    ) -> Tuning:
        """A validated copy with the given fields changed."""
    @staticmethod
    def from_toml(path: _PathArg) -> Tuning:
        """Reads a tuning from a TOML file that names every field exactly once.

        The threshold table is written as ``[[lateral_accel_threshold]]``
        entries with ``speed_mps`` and ``lateral_accel_mps2``.
        """
    def to_toml(self, path: _PathArg) -> None:
        """Writes every field to a TOML file; ``from_toml`` reads it back exactly."""
    def to_dict(self) -> dict[str, float | int | bool | list[tuple[float, float]] | tuple[float, float]]:
        """The fields as a dict (``Tuning(**t.to_dict()) == t``)."""
    def lateral_accel_threshold_at(self, speed_mps: _Real) -> float:
        """a_y,threshold(v), m/s²: linear in the table, constant beyond its ends."""
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, object]]: ...
    @property
    def prebrake_time_s(self) -> float:
        """Pre-braking duration t_pb = t1 − t0 in scenarios 1–3, s."""
    @property
    def use_prebraking(self) -> bool:
        """Whether the real-time step plans with pre-braking (scenarios 1–3)."""
    @property
    def max_heading_rad(self) -> float:
        """Largest heading ψ_max relative to the road during the manoeuvre, rad."""
    @property
    def max_curvature_rate_per_m_s(self) -> float:
        """Largest curvature rate ρ̇_max, 1/(m·s)."""
    @property
    def counter_steer_ratio(self) -> float:
        """Counter-steer ratio i_sb < 1: abs(ρ6) ≤ i_sb·abs(ρ2)."""
    @property
    def paths_per_side(self) -> int:
        """Paths per side n_tot (1…16)."""
    @property
    def stabilisation_time_s(self) -> float:
        """Stabilisation phase t9 − t8, s."""
    @property
    def presample_dt_s(self) -> float:
        """Step of the pre-sampling (discrete Fresnel) integration, s."""
    @property
    def lateral_margin_m(self) -> float:
        """Clearance kept between the body and the drivable-space edges, m."""
    @property
    def extra_offset(self) -> bool:
        """Use the t4→t5 straight phase to carry the widest path to the edge."""
    @property
    def min_speed_mps(self) -> float:
        """Below this speed no evasive path is planned, m/s."""
    @property
    def lateral_accel_threshold(self) -> list[tuple[float, float]]:
        """(speed_mps, lateral_accel_mps2) pairs, speeds strictly increasing."""
    @property
    def coarse_dt_s(self) -> float:
        """Step of the coarse time grid of the collision check, s."""
    @property
    def fine_dt_s(self) -> float:
        """Step of the fine grid handed to the motion controller, s."""
    @property
    def safety_margin_m(self) -> float:
        """Extra margin around the ego body in the collision check, m."""
    @property
    def cost_weight_lateral_accel(self) -> float:
        """Weight K_ay of the lateral-acceleration severity, s²/m."""
    @property
    def cost_weight_longitudinal_accel(self) -> float:
        """Weight K_ax of the longitudinal-acceleration severity, s²/m."""
    @property
    def cost_weight_proximity(self) -> float:
        """Weight K_prox of the proximity cost, dimensionless."""
    @property
    def proximity_reference_distance_m(self) -> float:
        """Distance scale of the proximity cost, m."""
    @property
    def tte_factor(self) -> float:
        """TTE = tte_factor · (t8 − t0), dimensionless in (0, 1]."""
    @property
    def trigger_margin_s(self) -> float:
        """Trigger window t_margin, s."""
    @property
    def warning_time_s(self) -> float:
        """Warning time t_warning, s."""
    @property
    def max_target_range_m(self) -> float:
        """Targets farther than this from the ego are out of range, m."""
    @property
    def controller_poles_per_s(self) -> tuple[float, float]:
        """The two freely placed closed-loop poles (σ1, σ2), real and < 0, 1/s."""
    @property
    def brake_split_front(self) -> float:
        """Front share i_f of the differential brake force (i_r = 1 − i_f)."""
    @property
    def combined_brake_share(self) -> float:
        """Share of the control effort given to differential braking in the combined mode."""
    @property
    def intervention_policy(self) -> _Policy:
        """Which branch acts while braking alone still avoids: "brake_first"
        (brake at the last moment, steer only when braking can no longer
        avoid), "warn_first" (warn instead of braking) or "paper" (the
        paper's trigger alone)."""
    @property
    def brake_margin_s(self) -> float:
        """Decision margin of the last-moment braking, s, in [0, 2]."""

@final
class ScenarioCapability:
    """The capability of one scenario of the paper's Table I."""

    @property
    def number(self) -> int:
        """The paper's scenario number, 1…6."""
    @property
    def pre_braking(self) -> bool:
        """Longitudinal pre-braking before the evasion (scenarios 1–3)."""
    @property
    def steering(self) -> bool:
        """Lateral motion by steering (scenarios 1, 3, 4, 6)."""
    @property
    def differential_braking(self) -> bool:
        """Lateral motion by differential braking (scenarios 2, 3, 5, 6)."""
    @property
    def decel_mps2(self) -> float:
        """Pre-braking deceleration a_x,min, m/s² (≤ 0; 0 without pre-braking)."""
    @property
    def speed_mps(self) -> float:
        """Speed after pre-braking (at t1), m/s; the input speed without."""
    @property
    def max_curvature_per_m(self) -> float:
        """ρ_max = min(ρ_steering + ρ_diff, ρ_fric, ρ_threshold), 1/m (≥ 0)."""
    @property
    def max_curvature_rate_per_m_s(self) -> float:
        """ρ̇_max, 1/(m·s) (the tuning constant)."""
    @property
    def curvature_steering_per_m(self) -> float:
        """Steady-state steering curvature at ``speed_mps``, 1/m (0 without steering)."""
    @property
    def curvature_differential_per_m(self) -> float:
        """Steady-state differential-braking curvature, 1/m (0 without)."""
    @property
    def curvature_friction_per_m(self) -> float:
        """Friction limit min(μ_f, μ_r)·g / v², 1/m."""
    @property
    def curvature_threshold_per_m(self) -> float:
        """Threshold limit a_y,threshold(v) / v², 1/m."""

@final
class Capabilities:
    """Capabilities of all six scenarios."""

    @property
    def scenarios(self) -> list[ScenarioCapability]:
        """The six scenarios in the paper's table order (numbers 1…6)."""
    def scenario(self, number: int) -> ScenarioCapability:
        """The scenario with the paper's number (1…6)."""
    @property
    def max_decel_mps2(self) -> float:
        """a_x,min, the largest deceleration, m/s² (≤ 0)."""
    @property
    def front_axle_load_n(self) -> float:
        """Front axle normal load at the measured a_x, N."""
    @property
    def rear_axle_load_n(self) -> float:
        """Rear axle normal load at the measured a_x, N."""
    def __len__(self) -> int: ...

def capabilities(
    vehicle: Vehicle,
    tuning: Tuning,
    *,
    speed_mps: _Real,
    accel_x_mps2: _Real = 0.0,
    mu_front: _Real = 1.0,
    mu_rear: _Real = 1.0,
    brake_effectiveness_front: _Real = 1.0,
    brake_effectiveness_rear: _Real = 1.0,
) -> Capabilities:
    """The vehicle's braking and turning capabilities now (paper §IV-A).

    Args:
        speed_mps: longitudinal speed v_x,0, in [0, 100] m/s.
        accel_x_mps2: measured longitudinal acceleration (negative braking).
        mu_front, mu_rear: tyre-road friction coefficients, in [0, 2].
        brake_effectiveness_front, brake_effectiveness_rear: S_f, S_r in [0, 1].

    Raises:
        InputError: an argument that is non-finite or out of range (named).
        TypeError: an argument of the wrong type (named).
    """

@final
class PathSamples:
    """Samples of a path: read-only float64 arrays of equal length, in the
    road-aligned frame at t0 (x along the road tangent, y left)."""

    @property
    def t(self) -> _FloatArray:
        """Time since t0, s."""
    @property
    def x(self) -> _FloatArray:
        """Position x of the reference point (CoG), m."""
    @property
    def y(self) -> _FloatArray:
        """Position y of the reference point (CoG), m (positive left)."""
    @property
    def heading(self) -> _FloatArray:
        """Heading of the path tangent, rad (continuous, not wrapped)."""
    @property
    def curvature(self) -> _FloatArray:
        """Total path curvature, 1/m (positive left)."""
    @property
    def speed(self) -> _FloatArray:
        """Speed along the path, m/s."""
    @property
    def accel_x(self) -> _FloatArray:
        """Longitudinal acceleration dv/dt, m/s² (0 after t9)."""
    @property
    def s(self) -> _FloatArray:
        """Arc length along the road reference line (Frenet s), m."""
    @property
    def d(self) -> _FloatArray:
        """Lateral offset from the road reference line (Frenet d), m."""
    @property
    def dt_s(self) -> float:
        """The grid step the samples were taken with, s (0 for ``sample_at``)."""
    def __len__(self) -> int: ...

@final
class Path:
    """One evasive (or reference) path: ten breakpoints t0…t9 of curvature and
    speed (paper §IV-B), sampled exactly, in the road-aligned frame at t0."""

    MAX_SAMPLES: ClassVar[int]
    """Most samples one ``sample()`` call returns."""

    @staticmethod
    def from_breakpoints(
        *,
        side: Literal["left", "right"],
        breakpoints: ArrayLike,
        heading_rad: _Real = 0.0,
        road_curvature_per_m: _Real = 0.0,
    ) -> Path:
        """A path from a (10, 3) array-like of (t_s, curvature_per_m, speed_mps)
        rows: t0 = 0, times non-decreasing, t9 > 0, speeds ≥ 0; and, so that
        every sample is finite: t9 ≤ 1000 s, speeds ≤ 1000 m/s, |curvature| ≤
        1000 1/m, |heading_rad| ≤ 100, |road_curvature_per_m| ≤ 1, every
        segment 0 s (a jump) or at least 1 µs long.

        Raises:
            InputError: naming ``breakpoints.time_s``,
                ``breakpoints.curvature_per_m``, ``breakpoints.speed_mps``,
                ``heading_rad`` or ``road_curvature_per_m``.
        """
    @staticmethod
    def constant_curvature(
        *,
        speed_mps: _Real,
        curvature_per_m: _Real,
        duration_s: _Real,
        heading_rad: _Real = 0.0,
        road_curvature_per_m: _Real = 0.0,
    ) -> Path:
        """The "no intervention" path: constant speed and curvature."""
    @property
    def side(self) -> Literal["left", "right"]:
        """Side of the manoeuvre."""
    @property
    def breakpoints(self) -> _FloatArray:
        """Read-only (10, 3) float64 array: columns t_s, curvature_per_m, speed_mps."""
    @property
    def t8_s(self) -> float:
        """t8: end of the evasive manoeuvre, s."""
    @property
    def duration_s(self) -> float:
        """t9: end of the path (after the stabilisation phase), s."""
    @property
    def road_curvature_per_m(self) -> float:
        """Road curvature κ the path was planned for, 1/m."""
    @property
    def initial_heading_rad(self) -> float:
        """Heading at t0 relative to the road, rad."""
    @property
    def max_lateral_offset_m(self) -> float:
        """Signed extreme Frenet offset d of the reference point over t0…t9, m."""
    def sample(self, dt_s: _Real) -> PathSamples:
        """Samples t0, t0 + dt_s, …, and exactly t9.

        Raises:
            InputError: ``dt_s`` not finite and > 0, or so small that the path
                would need more than ``Path.MAX_SAMPLES`` samples.
        """
    def sample_at(self, time_s: _Real) -> PathSamples:
        """The path state at one time (clamped to ≥ 0), as samples of length 1."""

def plan_paths(
    vehicle: Vehicle,
    tuning: Tuning,
    *,
    speed_mps: _Real,
    left_limit_m: _Real,
    right_limit_m: _Real,
    yaw_rate_radps: _Real = 0.0,
    heading_rad: _Real = 0.0,
    road_curvature_per_m: _Real = 0.0,
    scenario: int = 4,
    mu_front: _Real = 1.0,
    mu_rear: _Real = 1.0,
    accel_x_mps2: _Real = 0.0,
    brake_effectiveness_front: _Real = 1.0,
    brake_effectiveness_rear: _Real = 1.0,
) -> list[Path]:
    """Plans the evasive path set (paper §IV-B): left paths, then right paths.

    Args:
        speed_mps: ego speed, m/s.
        left_limit_m, right_limit_m: drivable space as lateral (Frenet d)
            offsets of its edges from the ego, m; ``right_limit_m <
            left_limit_m``.
        yaw_rate_radps: ego yaw rate, rad/s (sets the start curvature).
        heading_rad: ego heading relative to the road, rad (replanning).
        road_curvature_per_m: constant road curvature κ, 1/m.
        scenario: capability scenario of the paper's Table I, 1…6.
        mu_front, mu_rear: friction coefficients for the capabilities.
        accel_x_mps2, brake_effectiveness_front, brake_effectiveness_rear:
            as for :func:`capabilities`.

    Returns:
        The paths, possibly fewer than ``2 * tuning.paths_per_side``: none
        below ``tuning.min_speed_mps`` and none on a side without room.

    Raises:
        InputError: an argument that is non-finite, out of range or
            inconsistent (named).
        TypeError: an argument of the wrong type (named).
    """

@final
class Target:
    """A measured road user or obstacle: the centre of its box, the heading
    of its length axis, its size and its CTRA motion state (constant turn rate
    and acceleration), or an explicit predicted trajectory.

    Immutable and validated when built; ``replace(**changes)`` returns a
    validated copy. Poses are in the frame of the paths they are checked
    against: the road-aligned frame at t0 for :func:`evaluate_paths`, the
    ego's current vehicle frame for :meth:`Aes.step`.

    Args:
        x_m, y_m: box centre, m.
        heading_rad: heading of the length axis and of the velocity, rad.
        speed_mps: speed along the heading, m/s (≥ 0).
        length_m, width_m: full size, m (≥ 0).
        yaw_rate_radps: yaw rate ω, rad/s (positive to the left).
        accel_mps2: longitudinal acceleration, m/s² (a braking target stops
            and then holds its pose).
        kind: what the target is; a ``"static"`` target must have zero speed,
            yaw rate and acceleration.
        trajectory: an explicit prediction instead of CTRA: an array-like of
            shape (N, 4), rows (t_s, x_m, y_m, heading_rad), 1 ≤ N ≤
            ``Target.MAX_TRAJECTORY_POINTS``, times strictly increasing
            (prediction times, s since the measurement); poses are linearly
            interpolated and held at the ends.

    Raises:
        InputError: a field that is non-finite, negative (speed, sizes) or
            inconsistent (a moving ``"static"`` target); a trajectory of the
            wrong shape, with non-finite values (``trajectory.x_m``, ...) or
            non-increasing times (``trajectory.time_s``).
        TypeError: an argument of the wrong type.
    """

    MAX_TARGETS: ClassVar[int]
    """Most targets one call (:func:`evaluate_paths`, :meth:`Aes.step`) accepts."""
    MAX_TRAJECTORY_POINTS: ClassVar[int]
    """Most points of an explicit trajectory."""

    def __new__(
        cls,
        *,
        x_m: _Real,
        y_m: _Real,
        heading_rad: _Real,
        speed_mps: _Real,
        length_m: _Real,
        width_m: _Real,
        yaw_rate_radps: _Real = 0.0,
        accel_mps2: _Real = 0.0,
        kind: _Kind = "pedestrian",
        trajectory: ArrayLike | None = None,
    ) -> Target: ...
    def replace(
        self,
        *,
        x_m: _Real = ...,
        y_m: _Real = ...,
        heading_rad: _Real = ...,
        speed_mps: _Real = ...,
        length_m: _Real = ...,
        width_m: _Real = ...,
        yaw_rate_radps: _Real = ...,
        accel_mps2: _Real = ...,
        kind: _Kind = ...,
        trajectory: ArrayLike | None = ...,
    ) -> Target:
        """A validated copy with the given fields changed (``trajectory=None``
        drops an explicit prediction)."""
    def pose_at(self, time_s: _Real) -> tuple[float, float, float]:
        """The box pose (x_m, y_m, heading_rad) at prediction time ``time_s``
        (s since the measurement; negative times hold the measured pose).

        Raises:
            InputError: ``time_s`` is not finite.
        """
    def __eq__(self, value: object, /) -> bool: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, object]]: ...
    @property
    def x_m(self) -> float:
        """Box centre x, m."""
    @property
    def y_m(self) -> float:
        """Box centre y, m (positive to the left)."""
    @property
    def heading_rad(self) -> float:
        """Heading of the length axis (and of the velocity), rad."""
    @property
    def speed_mps(self) -> float:
        """Speed along the heading, m/s (≥ 0)."""
    @property
    def length_m(self) -> float:
        """Length along the heading, m."""
    @property
    def width_m(self) -> float:
        """Width, m."""
    @property
    def yaw_rate_radps(self) -> float:
        """Yaw rate ω, rad/s (positive to the left)."""
    @property
    def accel_mps2(self) -> float:
        """Longitudinal acceleration, m/s² (negative: braking)."""
    @property
    def kind(self) -> _Kind:
        """What the target is."""
    @property
    def trajectory(self) -> _FloatArray | None:
        """The explicit prediction, a read-only (N, 4) float64 array with
        columns (t_s, x_m, y_m, heading_rad), or None (CTRA)."""

@final
class DrivableSpace:
    """The drivable space around the ego (paper §IV-C).

    The band ``right_limit_m ≤ d ≤ left_limit_m`` of lateral offsets d from
    the road reference line through the ego, from ``REAR_EXTENT_M`` (20 m)
    behind to ``length_m`` ahead, on a road of constant curvature
    ``road_curvature_per_m``; cut into strips of ``strip_width_m`` from the
    right limit leftwards, each with its free longitudinal intervals.
    Immutable: :meth:`block` returns a new space.

    ``heading_to_road_rad`` is the ego heading relative to the road; only
    :meth:`Aes.step` uses it, and it is not validated here (``Aes.step``
    reports a bad value as its ``input_issue``).

    Raises:
        InputError: non-finite limits, ``strip_width_m`` or ``length_m`` not
            > 0, ``right_limit_m`` not < ``left_limit_m``, a curvature beyond
            the validity of the road frame (``|κ|·|limit| > 0.5`` or
            ``|κ|·(length_m + 20 m) > π/2``), more than 64 strips.
    """

    REAR_EXTENT_M: ClassVar[float]
    """Free space behind the origin, m."""

    def __new__(
        cls,
        *,
        left_limit_m: _Real,
        right_limit_m: _Real,
        strip_width_m: _Real = 0.5,
        length_m: _Real = 80.0,
        road_curvature_per_m: _Real = 0.0,
        heading_to_road_rad: _Real = 0.0,
    ) -> DrivableSpace: ...
    def block(self, *, x_min_m: _Real, x_max_m: _Real, y_min_m: _Real, y_max_m: _Real) -> DrivableSpace:
        """A copy with the region [x_min_m, x_max_m] × [y_min_m, y_max_m]
        removed.

        Road coordinates: x is the arc length s along the road, y the lateral
        offset d (the x, y of the road-aligned frame on a straight road). Every
        strip whose interior the region overlaps is blocked across its full
        width over the region's x-range (conservative by up to one strip).

        Raises:
            InputError: non-finite bounds, a minimum above its maximum, or a
                strip that would need more than 4 free intervals.
        """
    def contains_box(self, *, x_m: _Real, y_m: _Real, heading_rad: _Real, length_m: _Real, width_m: _Real) -> bool:
        """Whether the box (centre, heading, full size; road-aligned frame at
        the origin) lies in the free space (touching counts as inside)."""
    @property
    def strips(self) -> list[tuple[float, float, list[tuple[float, float]]]]:
        """The strips, right to left: ``(d_lo_m, d_hi_m, [(s_min_m, s_max_m),
        ...])`` with the free intervals sorted by s."""
    @property
    def left_limit_m(self) -> float:
        """Left limit (lateral offset d), m."""
    @property
    def right_limit_m(self) -> float:
        """Right limit (lateral offset d), m."""
    @property
    def strip_width_m(self) -> float:
        """Strip width, m (the leftmost strip may be narrower)."""
    @property
    def length_m(self) -> float:
        """Length of the space ahead of the origin, m."""
    @property
    def road_curvature_per_m(self) -> float:
        """Road curvature κ, 1/m."""
    @property
    def heading_to_road_rad(self) -> float:
        """Ego heading relative to the road, rad (used by ``Aes.step``)."""

@final
class StageCounts:
    """How many (sample, target) pairs each stage of the four-stage collision
    check decided; the check of a path stops at its first colliding pair."""

    @property
    def circumscribed_free(self) -> int:
        """Step 2: the circumscribed circles are disjoint (free)."""
    @property
    def inscribed_hit(self) -> int:
        """Step 3: two inscribed circles overlap (collision)."""
    @property
    def sat_free(self) -> int:
        """Step 4: the SAT found a separating axis (free)."""
    @property
    def sat_hit(self) -> int:
        """Step 4: the SAT found an overlap (collision)."""
    @property
    def total(self) -> int:
        """All decisions (the sum of the four counts)."""
    def to_dict(self) -> dict[str, int]:
        """The four counts as a dict."""
    def __eq__(self, value: object, /) -> bool: ...

@final
class PathEvaluation:
    """Verdict and cost of one path (paper §IV-C).

    Rejected when its swept body leaves the drivable space (checked first) or
    a collision with a target cannot be excluded. C_path = C_severity +
    C_proximity (dimensionless; the corrected, grid-independent cost terms of
    ``aes_core::ranking``).
    """

    @property
    def feasible(self) -> bool:
        """Inside the drivable space and collision-free."""
    @property
    def reason(self) -> Literal["ok", "drivable", "collision"]:
        """Why it was rejected; "drivable" takes precedence over "collision"."""
    @property
    def collision_time_s(self) -> float | None:
        """Coarse-grid time of the first possible collision, s (path clock), or
        None; computed even when the path also leaves the drivable space."""
    @property
    def target_index(self) -> int | None:
        """Index in ``targets`` of the target of that collision, or None."""
    @property
    def cost(self) -> float:
        """C_path = severity + proximity."""
    @property
    def severity_cost(self) -> float:
        """C_severity: weighted time-L2 norms of the lateral and longitudinal
        accelerations."""
    @property
    def proximity_cost(self) -> float:
        """C_proximity: K_prox times the time average of exp(−d_min/d_ref)."""
    @property
    def stage_counts(self) -> StageCounts:
        """Decisions per stage of the collision check."""
    @property
    def drivable_exit_time_s(self) -> float | None:
        """First coarse-grid time at which the swept body may leave the
        drivable space, s, or None."""

def evaluate_paths(
    vehicle: Vehicle,
    tuning: Tuning,
    paths: Iterable[Path],
    targets: Iterable[Target],
    drivable: DrivableSpace,
) -> list[PathEvaluation]:
    """Rejects and costs every path (paper §IV-C), in order.

    The drivable-space check of the swept body, then the four-stage
    collision check against the predicted targets (body inflated by
    ``tuning.safety_margin_m``, conservative between the coarse samples of
    ``tuning.coarse_dt_s``), then the cost. Paths, target poses and the
    drivable space share one frame: the road-aligned frame at the paths' t0.
    Runs without the GIL.

    Raises:
        InputError: more than 32 paths (``paths``) or more than
            ``Target.MAX_TARGETS`` (16) targets (``targets``).
        TypeError: an argument (or item) of the wrong type.
    """

def select_path(evaluations: Iterable[PathEvaluation]) -> int | None:
    """Index of the feasible evaluation with the lowest cost (ties: the
    lowest index; a NaN cost is never selected), or None (paper §IV-D)."""

def obb_intersects(
    boxes_a: ArrayLike, boxes_b: ArrayLike, *, threads: int | None = 1
) -> _BoolArray:
    """Whether each pair of rows of two box arrays intersects: the core's
    four-stage check (circumscribed circles, centred inscribed discs, then the
    exact separating-axis test; always the SAT's answer) on closed boxes
    (touching counts; so do pairs closer than ≈1.5 nm, the core's
    no-false-negative tolerance).

    Each array has shape (N, 5) with columns (cx, cy, heading, length, width):
    centre (m), heading of the length axis (rad), full sizes (m). A single row
    is used against every row of the other array.

    Args:
        threads: worker threads for large batches (at least 8192 pairs per
            thread; default 1, the calling thread, which keeps the GIL);
            None uses the machine's available parallelism. The answers do
            not depend on it.

    Raises:
        InputError: a shape other than (N, 5), row counts that differ (and
            neither is 1), a non-finite value, a negative size, or
            ``threads`` < 1; the message names the row and column (or the
            argument).
        TypeError: an argument that is not array-like.
    """

def obb_distance(
    boxes_a: ArrayLike, boxes_b: ArrayLike, *, threads: int | None = 1
) -> _FloatArray:
    """Euclidean distance between each pair of rows, m (0 when they
    intersect); arguments as for :func:`obb_intersects`."""

def lateral_gains(
    vehicle: Vehicle,
    *,
    speed_mps: _Real,
    poles: ArrayLike,
    mode: _Mode,
    combined_brake_share: _Real = 0.5,
) -> _FloatArray:
    """State-feedback gain K (paper §IV-G), a float64 array of shape (2, 4).

    Rows [δ (road-wheel angle, rad); M_z (yaw moment, N·m)], columns the
    tracking errors e = [y_e, ẏ_e, ψ_e, ψ̇_e] (path minus vehicle), for
    u = K·e + u_ff: the closed-loop error model A + B·K has the poles
    ``poles`` = (σ1, σ2) (1/s, real, < 0) plus the two poles of the
    single-track model at ``speed_mps``.

    Args:
        mode: "steering" (M_z row zero), "braking" (δ row zero) or
            "combined" (one virtual input: δ-row share 1 − s, M_z-row share
            s·a·C_f with s = ``combined_brake_share`` ∈ [0, 1]).

    Raises:
        InputError: ``speed_mps`` not > 0, a pole not finite and < 0
            (``poles``), ``combined_brake_share`` outside [0, 1], an unknown
            ``mode``.
    """

def feedforward(
    vehicle: Vehicle,
    *,
    speed_mps: _Real,
    curvature_per_m: _Real,
    mode: _Mode,
    steering_angle_rad: _Real = 0.0,
) -> tuple[float, float]:
    """Steady-state feed-forward (δ_ff [rad], M_ff [N·m]) on a circle of
    curvature ``curvature_per_m`` (1/m, positive left) at ``speed_mps``.

    "steering" and "combined": δ_ff = (l + K_us·u²)·κ, M_ff = 0. "braking":
    δ_ff is the driver's ``steering_angle_rad``, and M_ff = l·C_f·C_r/(C_f +
    C_r)·((l + K_us·u²)·κ − δ) so that the steady yaw rate is u·κ.

    Raises:
        InputError: ``speed_mps`` < 0 or a non-finite argument.
    """

def wheel_force_limits(
    vehicle: Vehicle,
    *,
    mu: _Real = 1.0,
    accel_x_mps2: _Real = 0.0,
    accel_y_mps2: _Real = 0.0,
) -> _FloatArray:
    """Largest brake force per wheel [fl, fr, rl, rr], N, float64 (4,): μ·F_z
    with quasi-static load transfer (``accel_x_mps2`` negative braking,
    ``accel_y_mps2`` positive left), capped by
    ``vehicle.max_brake_force_per_wheel_n``.

    Raises:
        InputError: ``mu`` < 0 or a non-finite argument.
    """

def allocate_brakes(
    vehicle: Vehicle,
    tuning: Tuning,
    yaw_moment_nm: _Real,
    *,
    mu: _Real = 1.0,
    accel_x_mps2: _Real = 0.0,
    accel_y_mps2: _Real = 0.0,
) -> _FloatArray:
    """Brake-force magnitudes [fl, fr, rl, rr] ≥ 0, N, float64 (4,), for the
    yaw moment ``yaw_moment_nm`` (N·m, positive left: the left wheels brake).

    M_z = (t_w/2)·(F_fl − F_fr + F_rl − F_rr): one side carries 2·|M_z|/t_w,
    split by ``tuning.brake_split_front``, within :func:`wheel_force_limits`;
    a saturated wheel's excess moves to the other wheel of that side, and
    only with both at their limits is the moment short.

    Raises:
        InputError: ``mu`` < 0 or a non-finite argument.
    """

def trigger_decision(*, ttc_s: _Real, tte_s: _Real, tuning: Tuning) -> _Trigger:
    """The evasive trigger (paper §IV-E), with m = ``tuning.trigger_margin_s``
    and w = ``tuning.warning_time_s``, boundaries inclusive:

    - TTC < TTE → "too_late";
    - TTE ≤ TTC ≤ TTE + m → "regulation";
    - TTE + m < TTC ≤ TTE + m + w → "warning";
    - otherwise, TTC = +inf (no collision predicted) or a NaN → "none".

    TTE = +inf (no feasible path) makes every finite TTC "too_late".
    """

@final
class EgoState:
    """The ego's motion in a fixed odometry frame (any frame that does not
    move with the car, consistent from cycle to cycle).

    Immutable, not validated: :meth:`Aes.step` reports a non-finite or
    out-of-range value in ``StepOutput.input_issue`` (``"ego.speed_mps"``,
    ...) and never raises for it. ``replace(**changes)`` returns a copy.
    """

    def __new__(
        cls,
        *,
        x_m: _Real,
        y_m: _Real,
        heading_rad: _Real,
        speed_mps: _Real,
        yaw_rate_radps: _Real,
        accel_x_mps2: _Real = 0.0,
        accel_y_mps2: _Real = 0.0,
        lateral_velocity_mps: _Real = 0.0,
    ) -> EgoState: ...
    def replace(
        self,
        *,
        x_m: _Real = ...,
        y_m: _Real = ...,
        heading_rad: _Real = ...,
        speed_mps: _Real = ...,
        yaw_rate_radps: _Real = ...,
        accel_x_mps2: _Real = ...,
        accel_y_mps2: _Real = ...,
        lateral_velocity_mps: _Real = ...,
    ) -> EgoState:
        """A copy with the given fields changed."""
    def __eq__(self, value: object, /) -> bool: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, object]]: ...
    @property
    def x_m(self) -> float:
        """CoG x in the odometry frame, m."""
    @property
    def y_m(self) -> float:
        """CoG y in the odometry frame, m."""
    @property
    def heading_rad(self) -> float:
        """Heading in the odometry frame, rad."""
    @property
    def speed_mps(self) -> float:
        """Longitudinal speed, m/s (valid range [0, 100])."""
    @property
    def yaw_rate_radps(self) -> float:
        """Yaw rate, rad/s (positive to the left)."""
    @property
    def accel_x_mps2(self) -> float:
        """Longitudinal acceleration, m/s² (negative when braking)."""
    @property
    def accel_y_mps2(self) -> float:
        """Lateral acceleration, m/s² (positive to the left)."""
    @property
    def lateral_velocity_mps(self) -> float:
        """Lateral velocity of the CoG in the vehicle frame, m/s (0: unknown)."""

@final
class StepOutput:
    """What one cycle of :meth:`Aes.step` decided and commands."""

    @property
    def state(self) -> _State:
        """State after this cycle."""
    @property
    def reason(self) -> str:
        """Why the state machine chose it, snake_case (e.g.
        ``"regulation_triggered"``, ``"manoeuvre_complete"``)."""
    @property
    def trigger(self) -> _Trigger:
        """The trigger decision of this cycle ("none" while regulating)."""
    @property
    def ttc_s(self) -> float:
        """Time to collision of the no-intervention path, s (inf: none)."""
    @property
    def tte_s(self) -> float:
        """Time to evade of the selected path, s (inf: no feasible path)."""
    @property
    def steering_angle_rad(self) -> float:
        """Road-wheel angle command, rad (the driver's angle when not steering)."""
    @property
    def yaw_moment_nm(self) -> float:
        """Yaw moment realised by the differential braking, N·m (left positive)."""
    @property
    def brake_forces_n(self) -> _FloatArray:
        """Brake-force magnitudes [fl, fr, rl, rr] ≥ 0, N, float64 (4,)."""
    @property
    def lateral_error_m(self) -> float:
        """Lateral tracking error y_e (path − vehicle), m (0 outside regulation)."""
    @property
    def heading_error_rad(self) -> float:
        """Heading tracking error ψ_e (path − vehicle), rad."""
    @property
    def selected_path(self) -> Path | None:
        """The path being driven (in regulation; in its own frame, see
        :attr:`Aes.active_frame`), else the selected candidate of this cycle
        (road-aligned frame at now), or None."""
    @property
    def selected_index(self) -> int | None:
        """Index of the selected candidate in :meth:`Aes.path_set`, or None."""
    @property
    def replanned(self) -> bool:
        """A new path replaced the active one this cycle."""
    @property
    def started(self) -> bool:
        """The manoeuvre started this cycle."""
    @property
    def paths_planned(self) -> int:
        """Paths planned this cycle."""
    @property
    def paths_feasible(self) -> int:
        """Feasible paths among them."""
    @property
    def manoeuvre_time_s(self) -> float | None:
        """Time along the active path, s (None outside regulation)."""
    @property
    def active_mode(self) -> _Mode | None:
        """The actuation the controller used, or None when passive."""
    @property
    def input_issue(self) -> str | None:
        """The input the core refused this cycle, by name (``"ego.speed_mps"``,
        ``"mu"``, ``"heading_to_road_rad"``, ...), or None."""
    @property
    def time_issue(self) -> Literal["stale", "jump"] | None:
        """Whether this cycle's ``time_s`` fitted the sequence of cycle times:
        ``"stale"`` (it did not advance: the inputs are treated as a perception
        loss), ``"jump"`` (more than 10 cycles forward or back: a running
        manoeuvre is aborted), or None (regular)."""
    @property
    def targets_in_range(self) -> int:
        """Targets within ``tuning.max_target_range_m`` used this cycle."""
    @property
    def dropped_targets(self) -> int:
        """Targets dropped this cycle (invalid after the frame change)."""
    @property
    def active_path_invalid(self) -> bool:
        """The active path failed its validity check this cycle."""
    @property
    def intervention(self) -> _Intervention:
        """The branch of the emergency policy that acted this cycle."""
    @property
    def deceleration_request_mps2(self) -> float:
        """Longitudinal deceleration request, m/s² (≥ 0); ``brake_forces_n`` carry it."""
    @property
    def braking_avoids(self) -> bool:
        """Whether braking alone (from now) avoids every predicted collision."""

@final
class Aes:
    """The AES function (paper Fig. "Proposed architecture"): configuration
    plus the memory carried between cycles.

    Each :meth:`step` runs every block once: capability estimation, path
    planning, rejection, ranking and selection, the TTC/TTE trigger,
    monitoring and replanning of the active path, state control and motion
    control. The core struct lives on the heap. PyO3's borrow flag
    serialises access: using one instance from two threads at once raises
    ``RuntimeError`` rather than racing.

    Args:
        mode: the actuation of the manoeuvre.
        cycle_dt_s: period of :meth:`step`, in [0.001, 1] s.

    Raises:
        InputError: an invalid ``cycle_dt_s`` or ``mode``.
        TypeError: an argument of the wrong type.
    """

    def __new__(cls, vehicle: Vehicle, tuning: Tuning, *, mode: _Mode = "combined", cycle_dt_s: _Real = 0.01) -> Aes: ...
    def step(
        self,
        *,
        time_s: _Real,
        ego: EgoState,
        targets: Iterable[Target],
        drivable: DrivableSpace,
        driver_steering_angle_rad: _Real = 0.0,
        driver_override: bool = False,
        perception_ok: bool = True,
        enable: bool = True,
        reset: bool = False,
        brake_fault: bool = False,
        steering_fault: bool = False,
        fatal_fault: bool = False,
        mu: _Real = 1.0,
        driver_brake_override: bool = False,
    ) -> StepOutput:
        """One cycle of the whole pipeline.

        Args:
            time_s: time of this cycle, s (monotonic).
            ego: the ego's motion in the odometry frame.
            targets: in the ego's current vehicle frame (x forward, y left,
                origin at the CoG), predictions starting now.
            drivable: the space along the road through the ego's CoG (limits
                relative to the ego), with the ego's ``heading_to_road_rad``.
            driver_steering_angle_rad: measured road-wheel angle, rad.
            driver_override: the driver acts against the manoeuvre.
            perception_ok: perception delivers a valid object list.
            enable: the function is switched on.
            reset: re-initialise after a fatal fault.
            brake_fault, steering_fault: the actuator cannot follow commands.
            fatal_fault: rules out further operation (latched until reset).
            mu: tyre-road friction estimate, valid range [0.05, 1.5].
            driver_brake_override: the driver overrides the brakes
                (accelerator, kick-down): the AES does not brake.

        Never raises for a per-cycle value (NaN, out of range): the core
        reports it in ``input_issue`` and does not intervene. Runs without the
        GIL.

        Raises:
            TypeError: an argument of the wrong type (flags must be bool).
            InputError: more than ``Target.MAX_TARGETS`` targets.
        """
    def reset(self) -> None:
        """Back to the initial memory (state "off"; the next enabled cycle
        initialises)."""
    @property
    def state(self) -> _State:
        """The current state."""
    @property
    def replans(self) -> int:
        """Replans since the last reset."""
    @property
    def mode(self) -> _Mode:
        """The actuation of the manoeuvre."""
    @property
    def cycle_dt_s(self) -> float:
        """Period of :meth:`step`, s."""
    @property
    def vehicle(self) -> Vehicle:
        """The vehicle."""
    @property
    def tuning(self) -> Tuning:
        """The tuning."""
    def path_set(self) -> list[Path]:
        """The path set of the last cycle that planned (left, then right;
        road-aligned frame of that cycle)."""
    def evaluations(self) -> list[PathEvaluation]:
        """The evaluations of :meth:`path_set`, in the same order."""
    def active_path(self) -> Path | None:
        """The path being driven (in its own frame, see :attr:`active_frame`),
        or None outside regulation."""
    @property
    def active_frame(self) -> tuple[float, float, float] | None:
        """Pose (x_m, y_m, heading_rad) of the active path's frame (the
        road-aligned frame at its t0) in the odometry frame, or None."""
    def fine_path(self) -> PathSamples | None:
        """The active path on the fine grid (``tuning.fine_dt_s``) as handed to
        the motion controller, in the path's frame, or None."""

# ------------------------------------------------------- closed-loop simulator

@final
class Scenario:
    """A closed-loop scenario (paper §V): road, ego, driver, sensor, plant,
    targets, static obstacles, control mode and timing, parsed strictly
    and validated (``docs/scenarios.md``). Immutable.

    Raises:
        InputError: a missing field, a value of the wrong type (``"20 km/h"``
            for ``ego.speed_mps``), an unknown field or a value out of range;
            ``field`` is the dotted path as the TOML spells it and ``path``
            the file.
    """

    @staticmethod
    def from_catalog(name: str) -> Scenario:
        """A built-in scenario (see :func:`scenario_catalog`); an unknown name
        raises InputError (field ``scenario``) listing the names."""
    @staticmethod
    def from_toml(path: _PathArg) -> Scenario:
        """Reads a scenario file (OSError when it cannot be read)."""
    @staticmethod
    def from_toml_str(text: str, *, file: str = "<string>") -> Scenario:
        """Parses a scenario document; ``file`` names it in errors."""
    @staticmethod
    def from_openscenario(path: _PathArg, parameters: Mapping[str, object] | None = None) -> Scenario:
        """Imports an ASAM OpenSCENARIO XML base scenario (``docs/ncap.md``);
        ``parameters`` replace its declared values. Refusals raise
        ``aes.openscenario.OpenScenarioError`` (a ValueError) naming the
        file, line and element or parameter. (Defined by the ``aes``
        package, in Python.)"""
    def with_mode(self, mode: _Mode) -> Scenario:
        """The same scenario with another control mode; its ``toml`` has the
        top-level ``control_mode`` replaced (comments kept)."""
    @property
    def name(self) -> str:
        """Scenario name (the catalog key for catalog scenarios)."""
    @property
    def description(self) -> str:
        """One-line description."""
    @property
    def duration_s(self) -> float:
        """Simulated duration, s."""
    @property
    def mode(self) -> _Mode:
        """How the AES may actuate."""
    @property
    def controller_rate_hz(self) -> float:
        """Controller (AES) cycle rate, Hz."""
    @property
    def plant_rate_hz(self) -> float:
        """Plant integration rate, Hz."""
    @property
    def stop_on_collision(self) -> bool:
        """Whether the run ends at the first contact."""
    @property
    def ego_speed_mps(self) -> float:
        """Initial ego speed, m/s."""
    @property
    def vehicle(self) -> Vehicle:
        """The ego vehicle."""
    @property
    def tuning(self) -> Tuning:
        """The AES calibration."""
    @property
    def target_labels(self) -> list[str]:
        """Labels of the moving targets in file order (channels ``target<i>.*``)."""
    @property
    def targets(self) -> list[dict[str, Any]]:
        """The moving targets (``label``, ``kind``, ``length_m``, ``width_m``,
        initial ``s_m``, ``d_m``, ``heading_rad``, ``speed_mps``)."""
    @property
    def obstacles(self) -> list[dict[str, Any]]:
        """The static obstacles (``label``, ``s_m``, ``d_m``, ``heading_rad``,
        ``length_m``, ``width_m``, ``occludes``)."""
    @property
    def road(self) -> dict[str, float]:
        """``left_edge_m``, ``right_edge_m``, ``lane_width_m``,
        ``curvature_per_m``, ``friction_coefficient``."""
    @property
    def path(self) -> str | None:
        """The file it was read from; None for the catalog or a string."""
    @property
    def source(self) -> str:
        """What errors name: the path, ``scenarios/<name>.toml`` for the
        catalog, or the ``file`` given to ``from_toml_str``."""
    @property
    def toml(self) -> str:
        """The TOML document that gives this scenario."""
    def to_dict(self) -> dict[str, Any]:
        """Every resolved field (defaults filled in) as nested dicts/lists."""

@final
class SimulationRun:
    """One finished closed-loop run (see :func:`run_scenario`)."""

    STATE_NAMES: ClassVar[tuple[_State, ...]]
    """The AES state words in code order: ``status.aes.state`` holds the index
    into this tuple."""

    @property
    def controller(self) -> Literal["aes", "aeb", "none"]:
        """Which controller drove the run."""
    @property
    def columns(self) -> list[str]:
        """Channel names in order of appearance (units in the names)."""
    @property
    def series(self) -> dict[str, _FloatArray]:
        """A new dict channel → read-only float64 array (one row per
        controller cycle plus the final state; NaN where a channel has no
        value)."""
    @property
    def summary(self) -> dict[str, Any]:
        """A copy of the summary (collision, impact speed, distances, extrema,
        activation time, ...)."""
    @property
    def metrics(self) -> dict[str, Any]:
        """A copy of the run's key figures, computed in Rust (the keys of
        ``aes simulate --json`` without ``mode`` and the ``aeb_baseline_*``
        figures; ∞ and "not applicable" as None)."""
    @property
    def plans(self) -> list[dict[str, Any]]:
        """The path sets the AES acted on (``kind`` "trigger", "replan" or
        "abort"): time, frame pose in the world, paths, feasibility, rejection
        reasons, costs and the selected index; empty for other controllers."""
    def __len__(self) -> int: ...

def scenario_catalog() -> list[tuple[str, str]]:
    """``[(name, description)]`` of the built-in scenarios, in catalog order."""

def run_scenario(
    scenario: Scenario, *, controller: Literal["aes", "aeb", "none"] = "aes"
) -> SimulationRun:
    """Runs ``scenario`` to its end (GIL released) with the AES, the AEB-only
    baseline or no intervention. Deterministic: same scenario, same bits."""
