"""aes.Vehicle and aes.Tuning: construction, attributes, immutability,
validation errors naming the field, TOML round trip and TOML errors naming
the field and the file."""

from __future__ import annotations

import inspect
import math
import pickle
import re
from pathlib import Path

import numpy as np
import pytest

import aes

VEHICLE_FIELDS = [
    "mass_kg",
    "yaw_inertia_kgm2",
    "cog_to_front_axle_m",
    "cog_to_rear_axle_m",
    "cog_height_m",
    "track_width_m",
    "cornering_stiffness_front_n_per_rad",
    "cornering_stiffness_rear_n_per_rad",
    "max_road_wheel_angle_rad",
    "max_road_wheel_rate_radps",
    "steering_ratio",
    "length_m",
    "width_m",
    "front_overhang_m",
    "max_brake_force_per_wheel_n",
    "wheel_radius_m",
    "steering_delay_s",
    "steering_time_constant_s",
    "steering_natural_frequency_radps",
    "steering_damping_ratio",
    "brake_time_constant_s",
]


def toml_keys(text: str) -> set[str]:
    """Top-level keys of a TOML text: `key = value` lines before the first
    table header, and the names of `[[table]]` headers."""
    top = re.split(r"^\[", text, maxsplit=1, flags=re.M)[0]
    keys = set(re.findall(r"^([a-z_0-9]+)\s*=", top, flags=re.M))
    keys |= set(re.findall(r"^\[\[([a-z_0-9]+)\]\]", text, flags=re.M))
    return keys


# ------------------------------------------------------------------ Vehicle


def test_vehicle_round_trips_through_keywords_and_exposes_every_field(vehicle):
    d = vehicle.to_dict()
    assert list(d) == VEHICLE_FIELDS
    rebuilt = aes.Vehicle(**d)
    assert rebuilt == vehicle
    assert hash(rebuilt) == hash(vehicle)
    for name, value in d.items():
        assert getattr(rebuilt, name) == value
    assert vehicle.mass_kg == 1800.0
    assert vehicle.wheelbase_m == pytest.approx(1.211 + 1.673)


def test_vehicle_derived_quantities_follow_the_single_track_model(vehicle):
    v = vehicle
    l = v.cog_to_front_axle_m + v.cog_to_rear_axle_m
    g = 9.80665
    assert v.static_front_axle_load_n == pytest.approx(v.mass_kg * g * v.cog_to_rear_axle_m / l)
    assert v.static_front_axle_load_n + v.static_rear_axle_load_n == pytest.approx(v.mass_kg * g)
    k_us = v.mass_kg / l * (
        v.cog_to_rear_axle_m / v.cornering_stiffness_front_n_per_rad
        - v.cog_to_front_axle_m / v.cornering_stiffness_rear_n_per_rad
    )
    assert v.understeer_gradient_rad_per_mps2 == pytest.approx(k_us)
    assert v.cog_to_front_bumper_m - v.cog_to_rear_bumper_m == pytest.approx(v.length_m)
    assert v.rear_overhang_m == pytest.approx(v.length_m - l - v.front_overhang_m)


def test_vehicle_is_frozen_and_replace_validates(vehicle):
    with pytest.raises(AttributeError):
        vehicle.mass_kg = 1000.0  # type: ignore[misc]
    heavier = vehicle.replace(mass_kg=2500)
    assert heavier.mass_kg == 2500.0 and vehicle.mass_kg == 1800.0
    assert heavier != vehicle
    assert heavier.replace(mass_kg=1800.0) == vehicle
    with pytest.raises(aes.InputError) as err:
        vehicle.replace(mass_kg=-3.0)
    assert str(err.value).startswith("mass_kg:")
    assert err.value.field == "mass_kg" and err.value.path is None


def test_vehicle_requires_every_field(vehicle):
    d = vehicle.to_dict()
    del d["width_m"]
    with pytest.raises(TypeError, match=r"^width_m: missing"):
        aes.Vehicle(**d)
    with pytest.raises(TypeError, match=r"^mass: unexpected keyword.*did you mean 'mass_kg'"):
        aes.Vehicle(**vehicle.to_dict(), mass=1.0)
    with pytest.raises(TypeError):
        aes.Vehicle(1800.0)  # type: ignore[misc]  # keyword-only


ACTUATOR_FIELDS = VEHICLE_FIELDS[-5:]


def test_vehicle_actuator_dynamics_are_optional_and_default_to_the_preset(vehicle, tmp_path: Path):
    d = vehicle.to_dict()
    for name in ACTUATOR_FIELDS:
        del d[name]
    assert aes.Vehicle(**d) == vehicle
    # The signature (help(), inspect, the generated stub) says which keywords may be omitted.
    params = inspect.signature(aes.Vehicle).parameters
    assert [n for n, p in params.items() if p.default is not inspect.Parameter.empty] == ACTUATOR_FIELDS
    stub = (Path(aes.__file__).parent / "_core.pyi").read_text()
    new = next(line for line in stub.splitlines() if "def __new__(cls, *, mass_kg" in line)
    assert all(f"{n}: builtins.float = ..." in new for n in ACTUATOR_FIELDS)
    assert "mass_kg: builtins.float," in new
    assert vehicle.steering_delay_s == 0.0 and vehicle.steering_time_constant_s == 0.1
    assert vehicle.steering_natural_frequency_radps == 0.0 and vehicle.brake_time_constant_s == 0.05
    assert vehicle.steering_equivalent_lag_s == pytest.approx(0.1)
    test_car = vehicle.replace(steering_delay_s=0.1, steering_natural_frequency_radps=8, steering_damping_ratio=0.7)
    assert test_car.steering_equivalent_lag_s == pytest.approx(0.1 + 2 * 0.7 / 8)
    # A vehicle file written before the actuator fields existed reads as the preset's.
    file = tmp_path / "old.toml"
    vehicle.to_toml(file)
    old = "\n".join(line for line in file.read_text().splitlines() if line.split(" = ")[0] not in ACTUATOR_FIELDS)
    file.write_text(old + "\n")
    assert aes.Vehicle.from_toml(file) == vehicle


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("steering_delay_s", 0.6),
        ("steering_delay_s", -0.01),
        ("steering_time_constant_s", 0.0),
        ("steering_natural_frequency_radps", 0.5),
        ("steering_natural_frequency_radps", float("nan")),
        ("steering_damping_ratio", 0.05),
        ("brake_time_constant_s", 3.0),
    ],
)
def test_vehicle_bad_actuator_field_is_named(vehicle, field, value):
    with pytest.raises(aes.InputError) as err:
        vehicle.replace(**{field: value})
    assert err.value.field == field


@pytest.mark.parametrize(
    ("field", "value", "exc"),
    [
        ("mass_kg", float("nan"), aes.InputError),
        ("mass_kg", 0.0, aes.InputError),
        ("yaw_inertia_kgm2", float("inf"), aes.InputError),
        ("cornering_stiffness_rear_n_per_rad", -1.0, aes.InputError),
        ("width_m", "wide", TypeError),
        ("steering_ratio", None, TypeError),
        ("track_width_m", True, TypeError),
        ("length_m", [4.8], TypeError),
        ("mass_kg", 10**400, aes.InputError),
    ],
)
def test_vehicle_bad_field_is_named(vehicle, field, value, exc):
    with pytest.raises(exc) as err:
        vehicle.replace(**{field: value})
    assert str(err.value).startswith(f"{field}:")
    assert isinstance(err.value, (ValueError, TypeError))


def test_vehicle_inconsistent_geometry_names_the_field(vehicle):
    # Shorter than wheelbase + front overhang.
    with pytest.raises(aes.InputError) as err:
        vehicle.replace(length_m=3.0)
    assert err.value.field == "length_m"


def test_vehicle_accepts_numpy_scalars(vehicle):
    v = vehicle.replace(mass_kg=np.float64(1500.0), steering_ratio=np.int64(16))
    assert v.mass_kg == 1500.0 and v.steering_ratio == 16.0
    assert type(v.mass_kg) is float


def test_vehicle_repr_evaluates_back(vehicle):
    text = repr(vehicle)
    assert text.startswith("Vehicle(mass_kg=1800.0,")
    assert eval(text, {"Vehicle": aes.Vehicle}) == vehicle


def test_vehicle_and_tuning_pickle_and_copy(vehicle, tuning):
    import copy

    odd = vehicle.replace(mass_kg=1999.5)
    assert pickle.loads(pickle.dumps(odd)) == odd
    assert copy.deepcopy(odd) == odd and copy.copy(odd) == odd
    t = tuning.replace(paths_per_side=4, lateral_accel_threshold=[(3.0, 4.0)])
    assert pickle.loads(pickle.dumps(t)) == t


# ------------------------------------------------------------------- Tuning


def test_tuning_defaults_are_the_standard_calibration(tuning):
    assert aes.Tuning() == tuning
    assert tuning.paths_per_side == 10
    assert tuning.lateral_accel_threshold == [(10.0, 9.0), (20.0, 8.0), (40.0, 6.0)]
    assert tuning.controller_poles_per_s == (-4.0, -5.0)
    assert tuning.extra_offset is True
    assert aes.Tuning(**tuning.to_dict()) == tuning
    assert eval(repr(tuning), {"Tuning": aes.Tuning}) == tuning


def test_tuning_threshold_table_interpolates(tuning):
    # Linear between the points, held constant outside.
    assert tuning.lateral_accel_threshold_at(15.0) == pytest.approx(8.5)
    assert tuning.lateral_accel_threshold_at(30.0) == pytest.approx(7.0)
    assert tuning.lateral_accel_threshold_at(0.0) == pytest.approx(9.0)
    assert tuning.lateral_accel_threshold_at(100.0) == pytest.approx(6.0)
    t = tuning.replace(lateral_accel_threshold=[[5, 4.0], (25.0, 2.0)])
    assert t.lateral_accel_threshold == [(5.0, 4.0), (25.0, 2.0)]
    assert t.lateral_accel_threshold_at(10.0) == pytest.approx(3.5)


def test_tuning_is_frozen(tuning):
    with pytest.raises(AttributeError):
        tuning.paths_per_side = 3  # type: ignore[misc]
    t = tuning.replace(paths_per_side=3, extra_offset=False, controller_poles_per_s=[-2, -3])
    assert (t.paths_per_side, t.extra_offset, t.controller_poles_per_s) == (3, False, (-2.0, -3.0))
    assert tuning.paths_per_side == 10
    assert hash(t) != hash(tuning) or t == tuning


@pytest.mark.parametrize(
    ("field", "value", "exc"),
    [
        ("paths_per_side", 0, aes.InputError),
        ("paths_per_side", 17, aes.InputError),
        ("paths_per_side", -1, aes.InputError),
        ("paths_per_side", 10**30, aes.InputError),
        ("paths_per_side", 3.0, TypeError),
        ("paths_per_side", True, TypeError),
        ("extra_offset", 1, TypeError),
        ("prebrake_time_s", float("nan"), aes.InputError),
        ("fine_dt_s", 0.5, aes.InputError),
        ("controller_poles_per_s", (1.0, -2.0), aes.InputError),
        ("controller_poles_per_s", (-1.0,), aes.InputError),
        ("controller_poles_per_s", "ab", TypeError),
        ("lateral_accel_threshold", [], aes.InputError),
        ("lateral_accel_threshold", "10,9", TypeError),
        ("lateral_accel_threshold", [(10.0, 9.0, 1.0)], aes.InputError),
        ("lateral_accel_threshold", [(i, 5.0) for i in range(9)], aes.InputError),
    ],
)
def test_tuning_bad_field_is_named(tuning, field, value, exc):
    with pytest.raises(exc) as err:
        tuning.replace(**{field: value})
    assert str(err.value).startswith(field)


def test_tuning_threshold_point_errors_name_the_column(tuning):
    with pytest.raises(aes.InputError) as err:
        tuning.replace(lateral_accel_threshold=[(20.0, 9.0), (10.0, 8.0)])
    assert err.value.field == "lateral_accel_threshold.speed_mps"
    with pytest.raises(TypeError, match=r"^lateral_accel_threshold.lateral_accel_mps2:"):
        tuning.replace(lateral_accel_threshold=[(20.0, "high")])


def test_tuning_unknown_keyword_is_a_type_error():
    with pytest.raises(TypeError, match=r"^paths_per_sides: unexpected keyword"):
        aes.Tuning(paths_per_sides=3)


# --------------------------------------------------------------------- TOML


def test_vehicle_toml_round_trip_is_exact(vehicle, tmp_path: Path):
    odd = vehicle.replace(mass_kg=1234.5678901234567, cog_height_m=0.1 + 0.2)
    file = tmp_path / "car.toml"
    odd.to_toml(file)
    text = file.read_text()
    assert toml_keys(text) == set(VEHICLE_FIELDS)
    back = aes.Vehicle.from_toml(str(file))
    assert back == odd
    assert back.cog_height_m == 0.1 + 0.2  # bit for bit, not approx


def test_tuning_toml_round_trip_is_exact(tuning, tmp_path: Path):
    odd = tuning.replace(
        paths_per_side=7,
        extra_offset=False,
        use_prebraking=True,
        lateral_accel_threshold=[(5.0, 8.25), (33.3, 6.1)],
        controller_poles_per_s=(-3.3, -7.0),
    )
    file = tmp_path / "tuning.toml"
    odd.to_toml(file)
    assert toml_keys(file.read_text()) == set(odd.to_dict())
    assert aes.Tuning.from_toml(file) == odd


def _write(tmp_path: Path, name: str, text: str) -> Path:
    file = tmp_path / name
    file.write_text(text)
    return file


def _vehicle_toml(vehicle: aes.Vehicle) -> str:
    return "".join(f"{k} = {v!r}\n" for k, v in vehicle.to_dict().items())


def test_toml_missing_field_names_field_and_file(vehicle, tmp_path):
    text = _vehicle_toml(vehicle).replace("width_m = 1.888\n", "")
    file = _write(tmp_path, "no_width.toml", text)
    with pytest.raises(aes.InputError) as err:
        aes.Vehicle.from_toml(file)
    assert err.value.field == "width_m"
    assert err.value.path == str(file)
    assert str(err.value).startswith("width_m: missing field")
    assert "no_width.toml" in str(err.value)


def test_toml_unknown_field_names_field_and_file(vehicle, tmp_path):
    file = _write(tmp_path, "extra.toml", _vehicle_toml(vehicle) + "mass_lb = 4000.0\n")
    with pytest.raises(aes.InputError) as err:
        aes.Vehicle.from_toml(file)
    assert err.value.field == "mass_lb"
    assert "unknown field" in str(err.value) and "extra.toml" in str(err.value)


def test_toml_wrong_type_names_field_file_and_line(vehicle, tmp_path):
    text = _vehicle_toml(vehicle).replace("track_width_m = 1.63", 'track_width_m = "wide"')
    line = 1 + text.splitlines().index('track_width_m = "wide"')
    file = _write(tmp_path, "typo.toml", text)
    with pytest.raises(aes.InputError) as err:
        aes.Vehicle.from_toml(file)
    assert err.value.field == "track_width_m"
    assert f"line {line}" in str(err.value) and "typo.toml" in str(err.value)


def test_toml_value_refused_by_the_core_names_field_and_file(vehicle, tmp_path):
    text = _vehicle_toml(vehicle).replace("mass_kg = 1800.0", "mass_kg = -5.0")
    file = _write(tmp_path, "negative.toml", text)
    with pytest.raises(aes.InputError) as err:
        aes.Vehicle.from_toml(file)
    assert err.value.field == "mass_kg" and err.value.path == str(file)
    assert str(err.value).startswith("mass_kg: must be")


def test_tuning_toml_wrong_type_in_table_names_the_column(tuning, tmp_path):
    file = tmp_path / "t.toml"
    tuning.to_toml(file)
    text = file.read_text().replace("lateral_accel_mps2 = 8.0", 'lateral_accel_mps2 = "x"')
    file.write_text(text)
    with pytest.raises(aes.InputError) as err:
        aes.Tuning.from_toml(file)
    assert err.value.field == "lateral_accel_mps2"


def test_tuning_toml_must_name_every_field(tuning, tmp_path):
    file = tmp_path / "t.toml"
    tuning.to_toml(file)
    text = "\n".join(l for l in file.read_text().splitlines() if not l.startswith("tte_factor"))
    file.write_text(text)
    with pytest.raises(aes.InputError) as err:
        aes.Tuning.from_toml(file)
    assert err.value.field == "tte_factor"


def test_toml_syntax_error_names_file(tmp_path):
    file = _write(tmp_path, "broken.toml", "mass_kg = = 3\n")
    with pytest.raises(aes.InputError) as err:
        aes.Vehicle.from_toml(file)
    assert "broken.toml" in str(err.value) and "line 1" in str(err.value)


def test_toml_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError) as err:
        aes.Vehicle.from_toml(tmp_path / "absent.toml")
    assert err.value.filename == str(tmp_path / "absent.toml")
    with pytest.raises(TypeError, match=r"^path:"):
        aes.Vehicle.from_toml(42)  # type: ignore[arg-type]


def test_toml_keys_cover_every_attribute(vehicle, tuning, tmp_path):
    # A field added to the Rust struct but not to the binding would be lost
    # by to_dict()/attributes while serde still writes it.
    for obj in (vehicle, tuning):
        file = tmp_path / "x.toml"
        obj.to_toml(file)
        assert toml_keys(file.read_text()) == set(obj.to_dict())
        for key in obj.to_dict():
            assert hasattr(obj, key)
            value = getattr(obj, key)
            if isinstance(value, str):
                # A word (Tuning.intervention_policy): one of its names.
                assert value in ("brake_first", "warn_first", "paper")
                continue
            assert not math.isnan(float(np.sum(np.asarray(value, dtype=float))))


def test_tuning_accepts_numpy_arrays_and_refuses_endless_iterables(tuning):
    import itertools

    t = tuning.replace(lateral_accel_threshold=np.array([[10, 9], [20, 8]]), controller_poles_per_s=np.array([-1.0, -2.0]))
    assert t.lateral_accel_threshold == [(10.0, 9.0), (20.0, 8.0)]
    assert t.controller_poles_per_s == (-1.0, -2.0)
    # Bounded reads: an endless iterator is refused, not consumed forever.
    with pytest.raises(aes.InputError, match=r"^lateral_accel_threshold: more than the capacity"):
        tuning.replace(lateral_accel_threshold=((v, 5.0) for v in itertools.count()))
    with pytest.raises(aes.InputError, match=r"^controller_poles_per_s:"):
        tuning.replace(controller_poles_per_s=itertools.count(-5))


# --------------------------------------------- the other sections of Aes

SECTIONS = {
    "state_machine": (aes.StateMachineTiming, {"abort_hold_s": 1.0, "perception_loss_tolerance_s": 0.3}),
    "plausibility": (
        aes.PlausibilityLimits,
        {
            "max_target_speed_mps": 100.0,
            "max_target_yaw_rate_radps": 10.0,
            "max_target_accel_mps2": 50.0,
            "max_target_size_m": 500.0,
            "max_trajectory_extent": 1e4,
            "max_heading_rad": 1e6,
        },
    ),
    "time_gap": (aes.TimeGapPolicy, {"max_time_gap_cycles": 10.0}),
}


@pytest.mark.parametrize("name", list(SECTIONS))
def test_a_section_defaults_to_the_standard_values_and_round_trips(name):
    cls, standard = SECTIONS[name]
    assert cls().to_dict() == standard
    assert cls() == cls.standard() and hash(cls()) == hash(cls.standard())
    field = next(iter(standard))
    changed = cls().replace(**{field: standard[field] / 2})
    assert getattr(changed, field) == standard[field] / 2 and changed != cls()
    assert cls(**changed.to_dict()) == changed
    assert pickle.loads(pickle.dumps(changed)) == changed
    assert eval(repr(changed), {cls.__name__: cls}) == changed  # noqa: S307
    assert "Some(" not in repr(changed)


@pytest.mark.parametrize(
    ("cls", "field", "value", "exc"),
    [
        (aes.StateMachineTiming, "abort_hold_s", -1.0, aes.InputError),
        (aes.StateMachineTiming, "perception_loss_tolerance_s", 61.0, aes.InputError),
        (aes.StateMachineTiming, "abort_hold_s", math.nan, aes.InputError),
        (aes.StateMachineTiming, "abort_hold_s", "1 s", TypeError),
        (aes.PlausibilityLimits, "max_target_speed_mps", 150.0, aes.InputError),
        (aes.PlausibilityLimits, "max_target_size_m", 0.0, aes.InputError),
        (aes.PlausibilityLimits, "max_heading_rad", True, TypeError),
        (aes.TimeGapPolicy, "max_time_gap_cycles", 0.5, aes.InputError),
        (aes.TimeGapPolicy, "max_time_gap_cycles", None, TypeError),
    ],
)
def test_a_bad_section_field_is_named(cls, field, value, exc):
    with pytest.raises(exc, match=f"^{field}") as info:
        cls(**{field: value})
    if exc is aes.InputError:
        assert info.value.field == field


def test_an_unknown_section_keyword_is_a_type_error():
    with pytest.raises(TypeError, match="abort_hold"):
        aes.StateMachineTiming(abort_hold=1.0)


def test_aes_takes_every_section_as_an_object_or_a_dict(vehicle, tuning):
    default = aes.Aes(vehicle, tuning)
    assert default.state_machine == aes.StateMachineTiming.standard()
    assert default.plausibility == aes.PlausibilityLimits.standard()
    assert default.time_gap == aes.TimeGapPolicy.standard()
    assert default.threat_gating is True
    timing = aes.StateMachineTiming(abort_hold_s=2.0)
    limits = aes.PlausibilityLimits(max_target_speed_mps=60.0)
    for sm, pl, tg in [
        (timing, limits, aes.TimeGapPolicy(max_time_gap_cycles=3)),
        ({"abort_hold_s": 2.0}, {"max_target_speed_mps": 60}, {"max_time_gap_cycles": 3.0}),
    ]:
        system = aes.Aes(vehicle, tuning, state_machine=sm, plausibility=pl, time_gap=tg, threat_gating=False)
        assert system.state_machine == timing
        assert system.plausibility == limits
        assert system.time_gap.max_time_gap_cycles == 3.0
        assert system.threat_gating is False
    # None is the standard section.
    assert aes.Aes(vehicle, tuning, state_machine=None).state_machine == timing.standard()


def test_aes_section_arguments_of_the_wrong_kind_are_named(vehicle, tuning):
    for name in ("state_machine", "plausibility", "time_gap"):
        with pytest.raises(TypeError, match=f"^{name}"):
            aes.Aes(vehicle, tuning, **{name: 1.0})
    with pytest.raises(TypeError, match="^state_machine"):
        aes.Aes(vehicle, tuning, state_machine=aes.TimeGapPolicy())
    with pytest.raises(TypeError, match="^threat_gating"):
        aes.Aes(vehicle, tuning, threat_gating=1)
    with pytest.raises(aes.InputError, match="^abort_hold_s") as info:
        aes.Aes(vehicle, tuning, state_machine={"abort_hold_s": -1.0})
    assert info.value.field == "abort_hold_s"
    with pytest.raises(TypeError, match="abort_hld_s"):
        aes.Aes(vehicle, tuning, state_machine={"abort_hld_s": 1.0})


def test_a_scenario_sets_the_sections_and_reports_them():
    base = aes.Scenario.from_catalog("vru-crossing")
    assert base.state_machine == aes.StateMachineTiming.standard()
    assert base.plausibility == aes.PlausibilityLimits.standard()
    assert base.time_gap == aes.TimeGapPolicy.standard()
    assert base.threat_gating is True
    s = base.replace(
        {
            "state_machine.abort_hold_s": 2.0,
            "plausibility.max_target_size_m": 50.0,
            "time_gap.max_time_gap_cycles": 4,
            "threat_gating": False,
        }
    )
    assert s.state_machine.abort_hold_s == 2.0
    assert s.plausibility == aes.PlausibilityLimits(max_target_size_m=50.0)
    assert s.time_gap.max_time_gap_cycles == 4.0
    assert s.threat_gating is False
    assert aes.Scenario.from_toml_str(s.toml).state_machine == s.state_machine
    d = s.to_dict()
    assert d["state_machine"]["abort_hold_s"] == 2.0 and d["threat_gating"] is False
    with pytest.raises(aes.InputError) as info:
        base.replace({"state_machine.abort_hold_s": -1.0})
    assert info.value.field == "state_machine.abort_hold_s"
