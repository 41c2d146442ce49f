"""Scenarios as values and sweeps (issue #14): `Scenario.replace`, pickling,
`aes.sweep` (grids, distributions, seeds, failures as rows, journal and
resume), `aes.sweep_summary` (Wilson intervals against published values)
and `aes sweep` on a small grid.

The sweeps run a shortened vru-crossing (the ego starts 40 m before the
crossing, 3 s simulated) so that each run costs a few milliseconds."""

from __future__ import annotations

import json
import math
import pickle
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import aes
from aes.cli import JSON_DIGITS, main
from aes.sweeps import Choice, Normal, TruncatedNormal, Uniform, _make_plan, parameter_columns, parse_spec, wilson_interval

pd = pytest.importorskip("pandas")


@pytest.fixture(scope="module")
def short() -> aes.Scenario:
    return aes.Scenario.from_catalog("vru-crossing").replace({"ego.s_m": -40.0, "duration_s": 3.0})


# ------------------------------------------------------------ replace


def test_replace_sets_the_fields_by_path_and_keeps_the_rest():
    base = aes.Scenario.from_catalog("vru-crossing")
    sc = base.replace({"ego.speed_mps": 25.0, "targets[0].speed_mps": 1.5, "road.friction_coefficient": 0.5})
    assert sc.ego_speed_mps == 25.0 and base.ego_speed_mps == 20.0
    assert sc.targets[0]["speed_mps"] == 1.5
    assert sc.road["friction_coefficient"] == 0.5
    assert sc.path is None and sc.name == base.name
    # Everything else is untouched: putting the three values back gives the original.
    back = sc.replace({"ego.speed_mps": 20.0, "targets[0].speed_mps": 1.0, "road.friction_coefficient": 1.2})
    assert back.to_dict() == base.to_dict()
    # Presets take overrides; missing tables are created; ints are accepted for floats.
    sc = base.replace({"ego.vehicle.mass_kg": 1900, "tuning.tte_factor": 0.7, "sensor.seed": 5})
    assert sc.vehicle.mass_kg == 1900.0 and sc.tuning.tte_factor == 0.7
    assert sc.to_dict()["sensor"]["seed"] == 5
    # The copy's document gives the copy.
    assert aes.Scenario.from_toml_str(sc.toml).to_dict() == sc.to_dict()


@pytest.mark.parametrize(
    ("path", "value"),
    [
        ("ego.speed_mps", 100.0),  # out of range
        ("ego.speed_mps", "fast"),  # wrong type
        ("targets[3].speed_mps", 1.0),  # no such target
        ("ego.speed_mps.x", 1.0),  # through a number
        ("ego..speed_mps", 1.0),  # malformed
        ("road.friction_coefficient", 5.0),
        ("ego.speed_mps", object()),  # not a TOML value
    ],
)
def test_replace_errors_name_the_path(path, value):
    base = aes.Scenario.from_catalog("vru-crossing")
    with pytest.raises(aes.InputError) as info:
        base.replace({path: value})
    assert info.value.field == path, str(info.value)
    assert path in str(info.value)


def test_replace_refuses_unknown_fields_naming_them():
    with pytest.raises(aes.InputError, match="sped_mps"):
        aes.Scenario.from_catalog("vru-crossing").replace({"ego.sped_mps": 1.0})
    with pytest.raises(TypeError, match="changes"):
        aes.Scenario.from_catalog("vru-crossing").replace([("ego.speed_mps", 1.0)])  # type: ignore[arg-type]


# ------------------------------------------------------------- pickle


def test_scenario_pickles_to_an_equal_scenario(short):
    for sc in (aes.Scenario.from_catalog("vru-parked-car"), short, short.with_mode("braking")):
        back = pickle.loads(pickle.dumps(sc))
        assert isinstance(back, aes.Scenario)
        assert back.to_dict() == sc.to_dict() and back.toml == sc.toml
        assert back.source == sc.source and back.path == sc.path and back.mode == sc.mode


def test_simulation_result_and_paths_pickle():
    result = aes.simulate("vru-crossing")
    back = pickle.loads(pickle.dumps(result))
    assert back.metrics() == result.metrics()
    assert back.summary == result.summary
    assert back.series.columns == result.series.columns
    for name in result.series:
        np.testing.assert_array_equal(back.series[name], result.series[name])
    assert len(back.plans) == len(result.plans) >= 1
    for a, b in zip(back.plans, result.plans):
        assert a.kind == b.kind and a.selected == b.selected
        for pa, pb in zip(a.paths, b.paths):
            np.testing.assert_array_equal(pa.breakpoints, pb.breakpoints)
            np.testing.assert_array_equal(pa.sample(0.05).y, pb.sample(0.05).y)
    assert back.baseline is not None and back.baseline.metrics() == result.baseline.metrics()


def test_threads_give_the_sequential_results(short):
    """The GIL is released: threads run simulations side by side, and each
    gives exactly the result of a sequential run."""
    scenarios = [short.replace({"ego.speed_mps": v}) for v in (14.0, 17.0, 20.0, 23.0)]
    sequential = [aes.simulate(s).metrics() for s in scenarios]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = [r.metrics() for r in pool.map(aes.simulate, scenarios)]
    assert threaded == sequential


# ------------------------------------------------------ distributions


def test_per_run_draws_depend_only_on_seed_and_run_index():
    random = {"a": Uniform(1.0, 2.0), "b": Normal(0.0, 1.0), "c": TruncatedNormal(0.0, 1.0, -0.5, 0.5), "d": Choice("xyz")}
    plan = _make_plan({"g": [1, 2]}, random, 50, 7, True)
    again = _make_plan({"g": [1, 2]}, random, 50, 7, True)
    other = _make_plan({"g": [1, 2]}, random, 50, 8, True)
    tasks = [plan.task(i) for i in range(plan.runs)]
    assert tasks == [again.task(i) for i in reversed(range(plan.runs))][::-1]
    assert tasks != [other.task(i) for i in range(plan.runs)]
    # Run 60 does not depend on how many runs the sweep has.
    assert _make_plan({"g": [1, 2, 3]}, random, 50, 7, True).task(60)[1] == tasks[60][1]
    assert [t[2]["g"] for t in tasks] == [1] * 50 + [2] * 50
    seeds = [t[1] for t in tasks]
    assert len(set(seeds)) == len(seeds) and all(0 <= s < 2**63 for s in seeds)
    a = np.array([t[2]["a"] for t in tasks])
    c = np.array([t[2]["c"] for t in tasks])
    assert a.min() >= 1.0 and a.max() < 2.0
    assert c.min() >= -0.5 and c.max() <= 0.5
    assert {t[2]["d"] for t in tasks} == {"x", "y", "z"}


def test_truncated_normal_has_the_truncated_moments():
    """Mean and variance of N(1, 2²) truncated to [0, 5]: μ + σ(φ(α)−φ(β))/Z
    and σ²[1 + (αφ(α)−βφ(β))/Z − ((φ(α)−φ(β))/Z)²]; 20000 draws, 5σ bands."""
    dist = TruncatedNormal(1.0, 2.0, 0.0, 5.0)
    rng = np.random.default_rng(3)
    x = np.array([dist.draw(rng) for _ in range(20000)])
    phi = lambda z: math.exp(-z * z / 2) / math.sqrt(2 * math.pi)  # noqa: E731
    cdf = lambda z: 0.5 * (1 + math.erf(z / math.sqrt(2)))  # noqa: E731
    al, be = -0.5, 2.0
    z = cdf(be) - cdf(al)
    mean = 1.0 + 2.0 * (phi(al) - phi(be)) / z
    var = 4.0 * (1 + (al * phi(al) - be * phi(be)) / z - ((phi(al) - phi(be)) / z) ** 2)
    assert abs(x.mean() - mean) < 5 * math.sqrt(var / x.size)
    assert abs(x.var() - var) < 0.05 * var


def test_bad_distributions_and_specs_are_refused():
    with pytest.raises(ValueError, match="high"):
        Uniform(2.0, 1.0)
    with pytest.raises(ValueError, match="std"):
        Normal(0.0, 0.0)
    with pytest.raises(ValueError, match="tail"):
        TruncatedNormal(0.0, 1.0, 50.0, 60.0)
    for spec in ("ego.speed_mps", "=1", "x=uniform(1)", "x=gauss(1,2)", "x=1:2", "x=3:1:1", "x=uniform(a,b)"):
        with pytest.raises(ValueError):
            parse_spec(spec)


def test_cli_specs_parse_to_grids_and_distributions():
    assert parse_spec("ego.speed_mps=10:30:5") == ("ego.speed_mps", [10, 15, 20, 25, 30])
    assert parse_spec("a=0.1:0.3:0.1") == ("a", [0.1, 0.2, pytest.approx(0.3)])
    assert parse_spec("control_mode=steering,braking") == ("control_mode", ["steering", "braking"])
    assert parse_spec("a=1.5") == ("a", [1.5])
    assert parse_spec("a=uniform(0.4, 1.2)") == ("a", Uniform(0.4, 1.2))
    assert parse_spec("a=normal(20,2)") == ("a", Normal(20, 2))
    assert parse_spec("a=truncnormal(20,2,15,25)") == ("a", TruncatedNormal(20, 2, 15, 25))
    assert parse_spec("a=choice(1,2,x)") == ("a", Choice([1, 2, "x"]))


# -------------------------------------------------------------- sweeps


def test_sweep_rows_are_the_runs_whatever_the_workers_and_chunks(short):
    kwargs = dict(
        grid={"ego.speed_mps": [16.0, 22.0]},
        random={"targets[0].speed_mps": Uniform(0.8, 1.6)},
        samples=3,
        seed=11,
        progress=False,
    )
    one = aes.sweep(short, workers=1, **kwargs)
    two = aes.sweep(short, workers=2, chunk_size=1, **kwargs)
    pd.testing.assert_frame_equal(one, two)
    assert list(one["run"]) == list(range(6))
    assert parameter_columns(one) == ["ego.speed_mps", "targets[0].speed_mps"]
    assert list(one["ego.speed_mps"]) == [16.0] * 3 + [22.0] * 3
    assert one["error"].isna().all()
    assert {"aes.collision", "aeb.collision", "aes.impact_speed_mps", "aeb.min_distance_m", "threat"} <= set(one.columns)
    # A row is the run it describes: the same scenario run by hand.
    row = one.iloc[4]
    sc = short.replace({"ego.speed_mps": 22.0, "targets[0].speed_mps": row["targets[0].speed_mps"], "sensor.seed": int(row["seed"])})
    metrics = aes.simulate(sc).metrics()
    assert bool(row["aes.collision"]) == metrics["collision"]
    assert bool(row["aeb.collision"]) == metrics["aeb_baseline_collision"]
    assert row["aes.min_distance_m"] == metrics["min_distance_m"]
    # The AEB-only car and the AES differ somewhere in the family (both systems are in every row).
    assert (one["aes.min_distance_m"] != one["aeb.min_distance_m"]).any()


def test_a_failing_run_is_a_row_and_a_bad_path_fails_at_once(short):
    df = aes.sweep(short, grid={"road.friction_coefficient": [1.0, 3.0]}, progress=False, reference=False)
    assert len(df) == 2
    assert pd.isna(df["error"].iloc[0])
    assert "road.friction_coefficient" in df["error"].iloc[1] and "InputError" in df["error"].iloc[1]
    assert math.isnan(df["aes.min_distance_m"].iloc[1])
    assert "threat" not in df.columns
    with pytest.raises(aes.InputError, match="speedmps"):
        aes.sweep(short, grid={"ego.speedmps": [1.0]}, progress=False)
    with pytest.raises(ValueError, match="backend"):
        aes.sweep(short, grid={"ego.speed_mps": [1.0]}, backend="spark", progress=False)


def test_a_killed_sweep_resumes_to_the_uninterrupted_result(short, tmp_path):
    kwargs = dict(grid={"ego.speed_mps": [15.0, 19.0, 23.0]}, random={"targets[0].speed_mps": Normal(1.2, 0.2)}, samples=2, seed=4, progress=False)
    journal = tmp_path / "j.jsonl"
    full = aes.sweep(short, journal=journal, **kwargs)
    lines = journal.read_text().splitlines()
    assert len(lines) == 1 + 6
    # Kill: keep the header, three finished runs and a torn line.
    journal.write_text("\n".join(lines[:4]) + "\n" + lines[4][:20])
    with pytest.raises(ValueError, match="resume"):
        aes.sweep(short, journal=journal, **kwargs)
    resumed = aes.sweep(short, journal=journal, resume=True, **kwargs)
    pd.testing.assert_frame_equal(resumed, full)
    assert len(journal.read_text().splitlines()) == 1 + 6
    # Another sweep's journal is refused.
    with pytest.raises(ValueError, match="another sweep"):
        aes.sweep(short, journal=journal, resume=True, **{**kwargs, "seed": 5})


# ----------------------------------------------------------- statistics


@pytest.mark.parametrize(
    ("successes", "trials", "low", "high"),
    [
        # Newcombe, "Two-sided confidence intervals for the single proportion",
        # Stat. Med. 17 (1998) 857-872, Table II, method 3 (Wilson score).
        (81, 263, 0.2553, 0.3662),
        (15, 148, 0.0624, 0.1605),
        (0, 20, 0.0, 0.1611),
        (1, 29, 0.0061, 0.1718),
    ],
)
def test_wilson_interval_matches_published_values(successes, trials, low, high):
    lo, hi = wilson_interval(successes, trials, 0.95)
    assert lo == pytest.approx(low, abs=5e-5) and hi == pytest.approx(high, abs=5e-5)


def _frame(rows):
    return pd.DataFrame(rows)


def test_summary_counts_and_intervals():
    rows = []
    # 10 threat runs: AES avoids 8, AEB 3; 4 non-threat runs, the AES activates in one; one error.
    for k in range(10):
        rows.append({
            "run": k, "seed": k, "ego.speed_mps": 10.0 + k, "error": None, "threat": True,
            "aes.collision": k >= 8, "aes.impact_speed_mps": 4.0 if k >= 8 else None, "aes.activated": True,
            "aes.evasion_side": "left" if k % 2 else "right", "aes.min_distance_m": 0.0 if k >= 8 else 1.0 + k,
            "aeb.collision": k >= 3, "aeb.impact_speed_mps": 9.0 if k >= 3 else None, "aeb.activated": True,
        })
    for k in range(10, 14):
        rows.append({
            "run": k, "seed": k, "ego.speed_mps": 10.0, "error": None, "threat": False,
            "aes.collision": False, "aes.impact_speed_mps": None, "aes.activated": k == 10,
            "aes.evasion_side": "left" if k == 10 else None, "aes.min_distance_m": 5.0,
            "aeb.collision": False, "aeb.impact_speed_mps": None, "aeb.activated": False,
        })
    rows.append({"run": 14, "seed": 14, "ego.speed_mps": 99.0, "error": "InputError: ego.speed_mps: out of range", "threat": None})
    s = aes.sweep_summary(_frame(rows), scenario="vru-crossing", worst=3)
    assert (s["runs"], s["errors"], s["threats"]) == (15, 1, 10)
    assert s["avoidance"]["aes"]["count"] == 8 and s["avoidance"]["aeb"]["count"] == 3
    assert s["avoidance"]["aes"]["interval"] == list(wilson_interval(8, 10))
    assert s["avoidance"]["aes"]["interval"][0] == pytest.approx(0.4902, abs=1e-4)
    red = s["impact_speed_reduction_mps"]
    # Runs 3..9 collide with AEB: 5 of them at 9 m/s avoided by the AES (9), 2 at 9 vs 4 (5).
    assert red["runs"] == 7 and red["max"] == 9.0 and red["min"] == 5.0
    assert red["mean"] == pytest.approx((5 * 9 + 2 * 5) / 7)
    assert s["interventions"]["aes"] == {"evade_left": 6, "evade_right": 5, "none": 3}  # no `intervention` metric
    assert s["interventions"]["aeb"] == {"brake": 10, "none": 4}
    assert s["false_interventions"]["count"] == 1 and s["false_interventions"]["runs"] == 4
    assert [w["run"] for w in s["worst"]] == [8, 9, 0]
    assert s["worst"][0]["command"] == "aes simulate vru-crossing --set ego.speed_mps=18.0 --set sensor.seed=8"
    # With the simulator's `intervention` metric, its words are counted.
    df = _frame(rows)
    df["aes.intervention"] = ["steer"] * 7 + ["brake"] * 3 + [None] * 5
    assert aes.sweep_summary(df)["interventions"]["aes"] == {"brake": 3, "none": 4, "steer": 7}
    json.dumps(s, allow_nan=False)
    assert "avoidance AES system" in aes.sweeps.format_summary(s)


# ------------------------------------------------------------------ CLI


def test_cli_sweep_writes_runs_plots_and_reruns_the_worst(short, tmp_path, capsys):
    scenario = tmp_path / "short.toml"
    scenario.write_text(short.toml)
    out = tmp_path / "runs.parquet"
    plots = tmp_path / "plots"
    argv = [
        "sweep", str(scenario), "--param", "ego.speed_mps=16:22:3", "--param", "targets[0].speed_mps=uniform(0.8,1.6)",
        "--samples", "2", "--seed", "3", "--out", str(out), "--plot", str(plots), "--json", "--no-progress",
    ]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    df = pd.read_parquet(out)
    assert len(df) == 6 and summary["runs"] == 6
    assert list(df["ego.speed_mps"]) == [16, 16, 19, 19, 22, 22]
    assert not (tmp_path / "runs.parquet.journal.jsonl").exists()
    assert {Path(p).name for p in summary["plots"]} >= {"impact_speed.png", "heatmap_ego_speed_mps_targets_0__speed_mps.png"}
    assert all(Path(p).stat().st_size > 1000 for p in summary["plots"])
    # The worst run, re-run with `aes simulate`, gives the row's outcome.
    worst = summary["worst"][0]
    row = df[df["run"] == worst["run"]].iloc[0]
    command = worst["command"].split()
    assert command[:3] == ["aes", "simulate", str(scenario)]
    assert main([*command[1:], "--json", "--no-plot"]) == 0
    rerun = json.loads(capsys.readouterr().out)
    assert rerun["collision"] == bool(row["aes.collision"])
    # Bit for bit, to the JSON document's precision (cli.JSON_DIGITS significant digits).
    assert rerun["min_distance_m"] == float(f"{row['aes.min_distance_m']:.{JSON_DIGITS}g}")
    # CSV, the same rows; the text summary fits a screen.
    csv = tmp_path / "runs.csv"
    assert main([*argv[:8], "--samples", "2", "--seed", "3", "--out", str(csv), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert len(text.splitlines()) <= 25 and "avoidance AES system" in text
    assert pd.read_csv(csv)["aes.min_distance_m"].tolist() == pytest.approx(df["aes.min_distance_m"].tolist())


def test_cli_sweep_resumes_from_its_journal(short, tmp_path, capsys):
    scenario = tmp_path / "short.toml"
    scenario.write_text(short.toml)
    out = tmp_path / "runs.csv"
    argv = ["sweep", str(scenario), "--param", "ego.speed_mps=15,20,25", "--out", str(out), "--no-progress", "--json"]
    journal = Path(f"{out}.journal.jsonl")
    assert main(argv) == 0
    full = pd.read_csv(out)
    capsys.readouterr()
    # A killed sweep left a journal with one finished run.
    aes.sweep(short.__class__.from_toml(scenario), grid={"ego.speed_mps": [15, 20, 25]}, journal=journal, progress=False, chunk_size=1)
    journal.write_text("\n".join(journal.read_text().splitlines()[:2]) + "\n")
    assert main(argv) == 2  # refuses to overwrite the journal
    assert "resume" in capsys.readouterr().err
    assert main([*argv, "--resume"]) == 0
    pd.testing.assert_frame_equal(pd.read_csv(out), full)
    assert main(["sweep", str(scenario), "--param", "ego.speed_mps"]) == 2
    assert main(["sweep", str(scenario), "--param", "ego.speedmps=1,2", "--no-progress"]) == 2


def test_scenario_road_reports_the_directions_of_travel() -> None:
    sc = aes.Scenario.from_catalog("vru-crossing")
    # The catalog's test track is one-way; defaults read as None.
    assert sc.road["one_way"] is True
    assert sc.road["centre_line_m"] is None and sc.road["oncoming_speed_mps"] is None
    two_way = sc.replace({"road.one_way": False, "road.centre_line_m": 1.75, "road.oncoming_speed_mps": 20.0})
    assert (two_way.road["one_way"], two_way.road["centre_line_m"], two_way.road["oncoming_speed_mps"]) == (False, 1.75, 20.0)
