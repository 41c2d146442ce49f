"""Euro NCAP variation files as a sweep source (issue #14 item 2): every test
point of a ``ParameterValueDistribution`` file is a base of the sweep, with
the grid and the draws applied on top. Rows are the points' runs (checked
against running each point directly), in the documented order, the same
with 1 or 2 workers and after a resume; refused points are rows with
``error`` set; malformed files are refused up front, naming the file.

The sweeps run a small variation file (tests/variation_files.py: the
shipped CCRs base scenario at 20 and 40 km/h, and two points the importer
refuses) and the shipped 2023 CCFhos variation file (two points)."""

from __future__ import annotations

import json
import os
import pickle
from pathlib import Path

import pytest

import aes
from aes.cli import JSON_DIGITS, main
from aes.openscenario import OpenScenarioError, expand_variation, ncap
from aes.sweeps import Choice, _make_plan, parameter_columns
from variation_files import AXES, CCFHOS_2023, CCRS_BASE, NCAP, write_variation

pd = pytest.importorskip("pandas")


@pytest.fixture(scope="module")
def variation(tmp_path_factory) -> Path:  # type: ignore[no-untyped-def]
    return write_variation(tmp_path_factory.mktemp("variation") / "ccrs_small.xosc")


GRID = {"road.friction_coefficient": [0.4, 1.0]}


@pytest.fixture(scope="module")
def combined(variation) -> pd.DataFrame:  # type: ignore[no-untyped-def]
    return aes.sweep(variation, grid=GRID, progress=False, workers=1)


# ------------------------------------------------------------------ rows


def test_a_shipped_variation_file_gives_one_row_per_test_point_with_its_ncap_outcome():
    points = expand_variation(CCFHOS_2023)
    df = aes.sweep(CCFHOS_2023, progress=False)
    assert len(df) == len(points) == 2
    assert list(df["variation_point"]) == [0, 1]
    assert list(df["scenario_file"]) == [p.scenario_file for p in points]
    assert [c for c in df.columns if c.startswith("osc.")] == [f"osc.{k}" for k in points[0].parameters]
    assert parameter_columns(df) == [f"osc.{k}" for k in points[0].parameters]
    # Numbers as numbers, text as text.
    assert list(df["osc.Ego_speed_kph"]) == [int(p.parameters["Ego_speed_kph"]) for p in points] == [50, 70]
    assert list(df["osc.Scenario_ID"]) == ["CCFhos", "CCFhos"]
    assert df["error"].isna().all()
    # Each row is its point as `aes ncap` runs it (same import, same simulator).
    for (_, row), point in zip(df.iterrows(), points):
        r = ncap.run_point("CCFhos", point, steering=False)
        for system, out in (("aes", r.aes), ("aeb", r.aeb)):
            assert bool(row[f"{system}.collision"]) == out["collision"]
            assert row[f"{system}.min_distance_m"] == out["min_distance_m"]
            if out["collision"]:
                assert row[f"{system}.impact_speed_mps"] * 3.6 == out["impact_speed_kph"]
    # The two points differ, so a row given the other point's scenario would fail above.
    assert df["aeb.impact_speed_mps"].iloc[0] != df["aeb.impact_speed_mps"].iloc[1]


def test_test_points_combine_with_a_grid_test_point_slowest(combined, variation):
    points = expand_variation(variation)
    assert len(points) == 6 and len(combined) == 6 * 2
    assert list(combined["run"]) == list(range(12))
    assert list(combined["variation_point"]) == [k for k in range(6) for _ in range(2)]
    assert list(combined["road.friction_coefficient"]) == [0.4, 1.0] * 6
    assert parameter_columns(combined) == ["osc.ImpactLocation", "osc.Ego_speed_kph", "osc.Target_catalogEntry", "road.friction_coefficient"]
    # 20, 40 and 30.5 km/h: one of them is not an integer, the column is float.
    assert combined["osc.Ego_speed_kph"].dtype == float
    assert list(combined["osc.Ego_speed_kph"][::2]) == [20.0, 40.0, 30.5] * 2
    assert list(combined["osc.ImpactLocation"][::2]) == [100] * 3 + [50] * 3
    # The refused points are rows naming the point and the importer's reason.
    refused = combined["variation_point"].isin([2, 5])
    assert combined.loc[~refused, "error"].isna().all()
    for _, row in combined[refused].iterrows():
        assert row["error"].startswith(f"OpenScenarioError: test point {row['variation_point']} of ccrs_small.xosc: ")
        assert "NCAP_Unicycle" in row["error"] and "not found" in row["error"]
        assert pd.isna(row["aes.collision"])
    # A row is its point with the grid value applied to the imported scenario, run by hand.
    for k in (1, 9):  # 40 km/h at friction 1.0 (impact 100 %); 40 km/h at 0.4 (50 %)
        row = combined.iloc[k]
        point = points[int(row["variation_point"])]
        sc = aes.Scenario.from_openscenario(point.scenario_file, point.parameters).replace(  # type: ignore[attr-defined]
            {"road.friction_coefficient": row["road.friction_coefficient"], "sensor.seed": int(row["seed"])}
        )
        m = aes.simulate(sc).metrics()
        assert bool(row["aes.collision"]) == m["collision"] and bool(row["aeb.collision"]) == m["aeb_baseline_collision"]
        assert row["aes.min_distance_m"] == m["min_distance_m"]
        assert row["aeb.max_deceleration_mps2"] == aes.simulate(sc).baseline.metrics()["max_deceleration_mps2"]
    # Friction changes the outcome somewhere (the grid really is applied on top).
    ok = combined[~refused]
    assert (ok["aeb.min_distance_m"][::2].to_numpy() != ok["aeb.min_distance_m"][1::2].to_numpy()).any()


def test_a_variation_sweep_is_the_same_whatever_the_workers_and_chunks(combined, variation):
    two = aes.sweep(variation, grid=GRID, progress=False, workers=2, chunk_size=1)
    pd.testing.assert_frame_equal(two, combined)


def test_random_draws_per_test_point_are_seeded_by_the_run_index(variation):
    random = {"sensor.position_noise_std_m": Choice([0.0, 0.05])}
    df = aes.sweep(variation, random=random, samples=2, seed=9, progress=False, reference=False)
    assert len(df) == 6 * 2 and list(df["variation_point"]) == [k for k in range(6) for _ in range(2)]
    # Run i draws from (seed, i) only, as in a sweep of one scenario.
    tasks = [_make_plan(None, random, 12, 9, True).task(i) for i in range(12)]
    assert list(df["seed"]) == [t[1] for t in tasks]
    assert list(df["sensor.position_noise_std_m"]) == [t[2]["sensor.position_noise_std_m"] for t in tasks]
    assert set(df["sensor.position_noise_std_m"]) == {0.0, 0.05}


def test_the_unit_of_work_a_worker_gets_needs_neither_the_files_nor_the_importer(combined, variation, monkeypatch):
    """The test points are imported on the driver; a worker (a remote Ray or
    Dask node without the user's files) gets their pickled scenarios."""
    import aes.openscenario.xosc as xosc
    from aes.sweep_sources import load_sources
    from aes.sweeps import sweep_runs

    bases = pickle.loads(pickle.dumps(load_sources(variation).bases))
    plan = _make_plan(GRID, None, None, 0, True, bases=len(bases))

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("a worker read an OpenSCENARIO file")

    monkeypatch.setattr(xosc, "parse_xml", refuse)
    monkeypatch.setattr(xosc._Importer, "build", refuse)
    picks = (0, 3, 5, 9)  # points 0, 1, 2 (refused) and 4
    rows = sweep_runs(bases, [plan.task(k) for k in picks], True, True)
    for k, row in zip(picks, rows):
        expected = combined.iloc[k]
        assert row["run"] == k and row["seed"] == expected["seed"] and row["osc.Ego_speed_kph"] == expected["osc.Ego_speed_kph"]
        if k == 5:
            assert row["error"] == expected["error"] and "aes.collision" not in row
        else:
            assert row["error"] is None and row["aes.min_distance_m"] == expected["aes.min_distance_m"]


# ------------------------------------------------------------- journal


def test_a_killed_variation_sweep_resumes_and_refuses_another_variation_file(combined, tmp_path):
    variation = write_variation(tmp_path / "ccrs_small.xosc")
    journal = tmp_path / "j.jsonl"
    full = aes.sweep(variation, grid=GRID, progress=False, journal=journal, chunk_size=2)
    pd.testing.assert_frame_equal(full.drop(columns="scenario_file"), combined.drop(columns="scenario_file"))
    lines = journal.read_text().splitlines()
    assert len(lines) == 1 + 12
    assert json.loads(lines[0])["variation"]["file"] == str(variation)
    # Killed: the header, five finished runs and a torn line.
    journal.write_text("\n".join(lines[:6]) + "\n" + lines[6][:15])
    with pytest.raises(ValueError, match="resume"):
        aes.sweep(variation, grid=GRID, progress=False, journal=journal)
    resumed = aes.sweep(variation, grid=GRID, progress=False, journal=journal, resume=True)
    pd.testing.assert_frame_equal(resumed, full)
    # Another variation file, the shipped one, a plain scenario: refused.
    other = write_variation(tmp_path / "other.xosc")
    for source in (other, CCFHOS_2023, aes.Scenario.from_openscenario(CCRS_BASE)):  # type: ignore[attr-defined]
        with pytest.raises(ValueError, match="another variation file"):
            aes.sweep(source, grid=GRID, progress=False, journal=journal, resume=True)
    # The same file with one value changed has other test points: refused.
    write_variation(variation, AXES.replace('value="40"', 'value="45"'))
    with pytest.raises(ValueError, match="another variation file or other test points"):
        aes.sweep(variation, grid=GRID, progress=False, journal=journal, resume=True)


# --------------------------------------------------------------- errors


def test_bad_variation_files_are_refused_up_front_naming_them(tmp_path):
    catalog = os.path.join(NCAP, "Catalogs", "Vehicles", "Vehicles.xosc")
    with pytest.raises(ValueError, match=r"Vehicles.xosc:\d+: <Catalog>: this is a catalog"):
        aes.sweep(catalog, progress=False)
    missing = tmp_path / "missing.xosc"
    with pytest.raises(ValueError, match=rf"{missing}: cannot read the file"):
        aes.sweep(missing, progress=False)
    stochastic = write_variation(tmp_path / "stochastic.xosc", "", distribution="Stochastic")
    with pytest.raises(OpenScenarioError, match=r"stochastic.xosc:\d+: <Stochastic>: stochastic distributions are not supported"):
        aes.sweep(stochastic, progress=False)
    unknown = write_variation(tmp_path / "unknown.xosc", '<DeterministicParameterDistribution parameterName="x"/>')
    with pytest.raises(OpenScenarioError, match=r"unknown.xosc:\d+: <DeterministicParameterDistribution>: element not supported"):
        aes.sweep(unknown, progress=False)
    broken = tmp_path / "broken.xosc"
    broken.write_text("<OpenSCENARIO><ParameterValueDistribution>")
    with pytest.raises(OpenScenarioError, match="broken.xosc: not well-formed XML"):
        aes.sweep(broken, progress=False)
    # The OpenSCENARIO parameters are the variation file's, not grid paths.
    with pytest.raises(ValueError, match=r"grid\['osc.Ego_speed_kph'\]: the osc.<Name> columns"):
        aes.sweep(CCFHOS_2023, grid={"osc.Ego_speed_kph": [30]}, progress=False)
    # A misspelt field path fails at once, on the imported scenario.
    with pytest.raises(aes.InputError, match="frictio_coefficient"):
        aes.sweep(CCFHOS_2023, grid={"road.frictio_coefficient": [0.5]}, progress=False)


def test_a_base_scenario_xosc_is_one_base_at_its_declared_parameters():
    df = aes.sweep(CCRS_BASE, grid={"ego.speed_mps": [8.0]}, progress=False, reference=False)
    assert "variation_point" not in df.columns and parameter_columns(df) == ["ego.speed_mps"]
    sc = aes.Scenario.from_openscenario(CCRS_BASE).replace({"ego.speed_mps": 8.0, "sensor.seed": int(df["seed"].iloc[0])})  # type: ignore[attr-defined]
    assert df["aes.min_distance_m"].iloc[0] == aes.simulate(sc).metrics()["min_distance_m"]


# ------------------------------------------------------------------ CLI


def test_cli_sweeps_a_variation_file_and_reruns_the_worst_point(combined, variation, tmp_path, capsys):
    out = tmp_path / "runs.parquet"
    argv = ["sweep", str(variation), "--param", "road.friction_coefficient=0.4,1.0", "--out", str(out), "--json", "--no-progress"]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    df = pd.read_parquet(out)
    assert (summary["runs"], summary["errors"]) == (12, 4)
    assert summary["parameters"] == parameter_columns(combined)
    assert {"variation_point", "scenario_file", "osc.ImpactLocation", "osc.Ego_speed_kph", "osc.Target_catalogEntry"} <= set(df.columns)
    assert list(df["osc.Ego_speed_kph"]) == list(combined["osc.Ego_speed_kph"])
    pd.testing.assert_series_equal(df["aes.min_distance_m"], combined["aes.min_distance_m"])
    assert not Path(f"{out}.journal.jsonl").exists()
    # The worst run re-runs with `aes simulate BASE.xosc --param ... --set ...`.
    worst = summary["worst"][0]
    row = df[df["run"] == worst["run"]].iloc[0]
    command = worst["command"].split()
    assert command[:3] == ["aes", "simulate", CCRS_BASE] and "--param" in command
    assert main([*command[1:], "--json", "--no-plot"]) == 0
    rerun = json.loads(capsys.readouterr().out)
    assert rerun["collision"] == bool(row["aes.collision"])
    assert rerun["min_distance_m"] == float(f"{row['aes.min_distance_m']:.{JSON_DIGITS}g}")
    # CSV and the text summary; --resume of a killed sweep gives the same table.
    csv = tmp_path / "runs.csv"
    journal = Path(f"{csv}.journal.jsonl")
    aes.sweep(variation, grid=GRID, progress=False, journal=journal, chunk_size=1)
    journal.write_text("\n".join(journal.read_text().splitlines()[:4]) + "\n")
    assert main([*argv[:4], "--out", str(csv), "--no-progress", "--resume"]) == 0
    text = capsys.readouterr().out
    assert "errors 4" in text and "osc.Ego_speed_kph" in text and "avoidance AES system" in text
    assert pd.read_csv(csv)["osc.Target_catalogEntry"].tolist() == df["osc.Target_catalogEntry"].tolist()
    # Help and errors.
    assert main(["sweep", "--help"]) == 0
    assert "variation file" in capsys.readouterr().out
    assert main(["sweep", str(tmp_path / "nope.xosc"), "--no-progress"]) == 2
    assert "nope.xosc: cannot read the file" in capsys.readouterr().err
