"""`aes simulate` and `aes scenarios`: one JSON object with the documented
keys and types, a readable summary, the figure PNGs; a bad scenario exits 2
with one line naming the field and the file, never a traceback."""

from __future__ import annotations

import json
import re
import struct
import subprocess
import sys
from pathlib import Path

import pytest

import aes
from aes.cli import main

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

#: Documented keys of `aes simulate --json` and their JSON types (None: null allowed).
KEYS: dict[str, tuple[type, ...]] = {
    "scenario": (str,),
    "collision": (bool,),
    "impact_speed_mps": (float, type(None)),
    "min_distance_m": (float, type(None)),
    "activated": (bool,),
    "trigger_ttc_s": (float, type(None)),
    "replans": (int,),
    "max_lateral_error_m": (float, type(None)),
    "max_lateral_accel_mps2": (float,),
    "lateral_offset_at_1s_m": (float, type(None)),
    "aeb_baseline_collision": (bool, type(None)),
    "aeb_baseline_impact_speed_mps": (float, type(None)),
}


def png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def crossing_json(tmp_path_factory) -> tuple[dict, Path]:
    """`aes simulate --json --plot` on the default scenario, run once."""
    png = tmp_path_factory.mktemp("cli") / "crossing.png"
    out = subprocess.run(
        [sys.executable, "-m", "aes.cli", "simulate", "--json", "--plot", str(png)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.count("\n") == 1  # one JSON object on one line
    return json.loads(out.stdout), png


def test_json_has_the_documented_keys_and_types(crossing_json):
    document, _ = crossing_json
    for key, types in KEYS.items():
        assert key in document, key
        assert isinstance(document[key], types), (key, document[key])
        if bool not in types and isinstance(document[key], bool):
            pytest.fail(f"{key} is a bool")  # bool is an int subclass
    assert document["scenario"] == "vru-crossing"


def test_json_reports_the_papers_simulation(crossing_json):
    d, _ = crossing_json
    assert d["collision"] is False and d["impact_speed_mps"] is None
    assert d["min_distance_m"] > 0.0
    assert d["activated"] is True and 0.0 < d["trigger_ttc_s"] < 1.0
    assert d["aeb_baseline_collision"] is True and d["aeb_baseline_impact_speed_mps"] > 5.0
    assert d["replans"] == 0
    # The lateral offset 1 s after the trigger points to the evasion side.
    assert (d["lateral_offset_at_1s_m"] > 0.0) == (d["evasion_side"] == "left")


def test_json_is_the_library_result(crossing_json):
    """The command line prints what `aes.simulate(...).metrics()` returns
    (another process: the runs are bit-reproducible), floats rounded to
    aes.cli.JSON_DIGITS significant digits."""
    from aes.cli import _rounded

    d, png = crossing_json
    expected = aes.simulate("vru-crossing").metrics()
    expected["plot"] = str(png)
    expected["csv"] = None
    assert d == _rounded(expected)


def test_plot_writes_a_png(crossing_json):
    _, png = crossing_json
    width, height = png_size(png)
    assert width >= 800 and height >= 1000
    assert png.stat().st_size > 50_000


def test_summary_lines_and_default_plot_name(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = main(["simulate", "lane-change-65-braking", "--no-baseline"])
    out, err = capsys.readouterr()
    assert code == 0, err
    lines = out.splitlines()
    keys = [line.split("  ")[0] for line in lines]
    assert keys[:3] == ["scenario", "AES", "outcome"]
    # Aligned: every value starts in the same column.
    starts = {len(line) - len(line[len(k):].lstrip()) for line, k in zip(lines, keys)}
    assert len(starts) == 1
    assert "lane-change-65-braking (mode braking)" in lines[0]
    assert "no collision" in out and "AEB baseline" not in out
    png_size(tmp_path / "lane-change-65-braking.png")


def test_compare_modes_json(capsys):
    code = main(["simulate", "lane-change-65-combined", "--compare-modes", "--json", "--no-plot", "--no-baseline"])
    out, err = capsys.readouterr()
    assert code == 0, err
    document = json.loads(out)
    assert list(document["modes"]) == ["steering", "braking", "combined"]
    for mode, m in document["modes"].items():
        assert m["mode"] == mode and isinstance(m["collision"], bool)
        assert isinstance(m["lateral_offset_at_1s_m"], (float, type(None)))
        assert m["aeb_baseline_collision"] is None  # --no-baseline
    # Braking only never steers, whatever the file's own mode.
    assert document["modes"]["braking"]["max_road_wheel_angle_rad"] == 0.0
    assert document["plot"] is None


def test_mode_override(capsys):
    code = main(["simulate", "lane-change-65-combined", "--mode", "braking", "--json", "--no-baseline"])
    out, _ = capsys.readouterr()
    assert code == 0
    document = json.loads(out)
    assert document["mode"] == "braking" and document["max_road_wheel_angle_rad"] == 0.0


def test_scenarios_lists_the_catalog(capsys):
    assert main(["scenarios"]) == 0
    out, _ = capsys.readouterr()
    for name, description in aes.scenarios():
        assert any(name in line and description in line for line in out.splitlines())
    assert main(["scenarios", "--json"]) == 0
    document = json.loads(capsys.readouterr()[0])
    assert document["default"] == "vru-crossing"
    assert [s["name"] for s in document["scenarios"]] == [n for n, _ in aes.scenarios()]


def write_broken(tmp_path: Path, pattern: str, new: str) -> Path:
    """vru-crossing with the one line matching ``pattern`` (in the order of
    the file: the first match) replaced."""
    text = aes.load_scenario("vru-crossing").toml
    changed, n = re.subn(pattern, new, text, count=1, flags=re.MULTILINE)
    assert n == 1, pattern
    path = tmp_path / "broken.toml"
    path.write_text(changed)
    return path


@pytest.mark.parametrize(
    ("pattern", "new", "field"),
    [
        (r"^speed_mps = [0-9.]+$", 'speed_mps = "20 km/h"', "ego.speed_mps"),
        (r"^duration_s = [0-9.]+\n", "", "duration_s"),
        (r"^range_m = ", "range_km = ", "sensor.range_km"),
        (r"(?<=\[\[targets\]\])((?:\n.*)*?\n)speed_mps = [0-9.]+", r"\1speed_mps = true", "targets[0].speed_mps"),
    ],
)
def test_bad_scenario_exits_2_with_one_line_naming_field_and_file(tmp_path, capsys, pattern, new, field):
    path = write_broken(tmp_path, pattern, new)
    code = main(["simulate", str(path), "--json"])
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("aes: error: ")
    assert field in err and str(path) in err


def test_no_traceback_from_the_real_command(tmp_path):
    path = write_broken(tmp_path, r"^speed_mps = [0-9.]+$", 'speed_mps = "20 km/h"')
    for argv in (["simulate", str(path)], ["simulate", "no-such-scenario"], ["simulate", str(tmp_path / "missing.toml")], ["simulate", "--mode", "sideways"]):
        out = subprocess.run([sys.executable, "-m", "aes.cli", *argv], capture_output=True, text=True, timeout=120)
        assert out.returncode == 2, argv
        assert "Traceback" not in out.stderr
        assert out.stderr.count("\n") == 1, out.stderr
    assert not (tmp_path / "broken.png").exists()


def test_unknown_name_points_to_the_catalog(capsys):
    assert main(["simulate", "no-such-scenario"]) == 2
    err = capsys.readouterr()[1]
    assert "scenario: unknown scenario `no-such-scenario`" in err and "vru-crossing" in err
