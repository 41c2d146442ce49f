"""The `aes` command line: `aes plan` table, JSON and PNG output; bad input
exits 2 with one line on stderr and no traceback."""

from __future__ import annotations

import json
import os
import re
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import aes
from aes.cli import main

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_plan_json_and_plot(tmp_path, capsys, vehicle, tuning):
    png = tmp_path / "out.png"
    code = main(["plan", "--plot", str(png), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    document = json.loads(out)
    assert out.count("\n") == 1  # one JSON object on one line
    width, height = png_size(png)
    assert width >= 600 and height >= 300
    assert png.stat().st_size > 10_000  # a real picture, not an empty canvas
    # The JSON describes the same path set the library plans.
    expected = aes.plan_paths(vehicle, tuning, speed_mps=20.0, left_limit_m=3.5, right_limit_m=-1.5, scenario=4)
    assert [p["side"] for p in document["paths"]] == [p.side for p in expected]
    for got, path in zip(document["paths"], expected):
        assert np.array_equal(np.array(got["breakpoints"]), path.breakpoints)
        # Figures are rounded to 12 significant digits (aes.cli.JSON_DIGITS),
        # the breakpoints are exact.
        assert got["t8_s"] == pytest.approx(path.t8_s, rel=1e-11, abs=0.0)
        assert got["lateral_reach_m"] == pytest.approx(path.max_lateral_offset_m, rel=1e-11, abs=0.0)
        assert abs(got["max_curvature_per_m"]) == pytest.approx(np.max(np.abs(path.breakpoints[:, 1])), rel=1e-11, abs=0.0)
    assert document["input"]["speed_mps"] == 20.0
    assert document["plot"] == str(png)


def test_plan_table_lists_every_path(capsys):
    code = main(["plan", "--speed-mps", "15", "--left-limit-m", "4", "--right-limit-m", "-2.5", "--scenario", "1"])
    out, _ = capsys.readouterr()
    assert code == 0
    rows = [line for line in out.splitlines() if re.match(r"^\s*\d+\s+(left|right)\s+[-\d.]+\s", line)]
    sides = [row.split()[1] for row in rows]
    assert sides and set(sides) == {"left", "right"}
    assert sides == sorted(sides)  # "left" rows before "right" rows
    assert "t8 [s]" in out and "lateral reach [m]" in out
    assert f"{sides.count('left')} left and {sides.count('right')} right paths" in out
    # The reaches printed are within the limits given on the command line.
    reaches = [float(row.split()[-1]) for row in rows]
    assert max(reaches) < 4.0 and min(reaches) > -2.5


def test_plan_reads_vehicle_and_tuning_files(tmp_path, capsys, vehicle, tuning):
    vfile, tfile = tmp_path / "v.toml", tmp_path / "t.toml"
    vehicle.replace(width_m=2.2).to_toml(vfile)
    tuning.replace(paths_per_side=3).to_toml(tfile)
    code = main(["plan", "--vehicle", str(vfile), "--tuning", str(tfile), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    paths = json.loads(out)["paths"]
    assert len(paths) == 6
    # A wider car keeps its centre farther from the left limit.
    assert max(p["lateral_reach_m"] for p in paths) <= 3.5 - 1.1 - tuning.lateral_margin_m + 1e-3


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["plan", "--right-limit-m", "5"], "--right-limit-m"),
        (["plan", "--speed-mps", "nan"], "--speed-mps"),
        (["plan", "--speed-mps", "fast"], "--speed-mps"),
        (["plan", "--scenario", "9"], "--scenario"),
        (["plan", "--scenario", "4.5"], "--scenario"),
        (["plan", "--heading-rad", "3"], "--heading-rad"),
        (["plan", "--vehicle", "/nonexistent/car.toml"], "/nonexistent/car.toml"),
        (["plan", "--bogus"], "--bogus"),
        (["fly"], "fly"),
        ([], "COMMAND"),
    ],
)
def test_bad_input_exits_2_with_one_line(argv, needle, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert needle in lines[0]
    assert "Traceback" not in err


def test_bad_toml_file_names_field_and_file(tmp_path, capsys, vehicle):
    file = tmp_path / "car.toml"
    vehicle.to_toml(file)
    file.write_text(file.read_text().replace("mass_kg = 1800.0", 'mass_kg = "heavy"'))
    code = main(["plan", "--vehicle", str(file)])
    _, err = capsys.readouterr()
    assert code == 2
    assert "mass_kg" in err and "car.toml" in err and len(err.strip().splitlines()) == 1


def test_unwritable_plot_exits_2(tmp_path, capsys):
    code = main(["plan", "--plot", str(tmp_path / "missing-dir" / "out.png")])
    _, err = capsys.readouterr()
    assert code == 2 and "missing-dir" in err and "Traceback" not in err


def test_the_module_runs_as_a_process_without_traceback(tmp_path):
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    bad = subprocess.run(
        [sys.executable, "-m", "aes.cli", "plan", "--left-limit-m", "-4"],
        capture_output=True, text=True, env=env, timeout=120,
    )
    assert bad.returncode == 2
    assert bad.stderr.startswith("aes: error: ") and "Traceback" not in bad.stderr
    good = subprocess.run(
        [sys.executable, "-m", "aes.cli", "plan", "--json"], capture_output=True, text=True, env=env, timeout=120
    )
    assert good.returncode == 0, good.stderr
    assert json.loads(good.stdout)["paths"]


def test_help_and_version_exit_0(capsys):
    assert main(["--version"]) == 0
    assert aes.__version__ in capsys.readouterr().out
    assert main(["plan", "--help"]) == 0
    assert "--speed-mps" in capsys.readouterr().out
