"""What a new user or a script trips over in the command line (issue 15,
item 6): where `--plot` writes, usage errors instead of silent fallbacks, why
`aes plan` found no path, dropped targets said in the summary, `python -m
aes`, `aes scenarios --show`, `--fail-on-collision`, the progress line,
rounded JSON floats, `SimulationResult.to_dataframe()` and `--csv`."""

from __future__ import annotations

import io
import json
import math
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import aes
from aes.cli import EXIT_COLLISION, JSON_DIGITS, _Progress, main

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: A short run that never intervenes (about 7 s simulated).
QUIET = ["simulate", "vru-no-threat", "--no-baseline"]


def run(argv: list[str], capsys) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


# ------------------------------------------------------------------ --plot


def test_plot_into_an_existing_directory_writes_inside_it(tmp_path, capsys):
    figs = tmp_path / "figs"
    figs.mkdir()
    code, out, err = run([*QUIET, "--json", "--plot", str(figs)], capsys)
    assert code == 0, err
    inside = figs / "vru-no-threat.png"
    assert inside.read_bytes()[:8] == PNG_SIGNATURE
    assert not (tmp_path / "figs.png").exists()
    assert json.loads(out)["plot"] == str(inside)


def test_plot_without_extension_reports_the_file_it_wrote(tmp_path, capsys):
    target = tmp_path / "noext"
    code, out, err = run([*QUIET, "--json", "--plot", str(target)], capsys)
    assert code == 0, err
    reported = Path(json.loads(out)["plot"])
    assert reported.exists() and reported.read_bytes()[:8] == PNG_SIGNATURE
    assert reported == tmp_path / "noext.png"


@pytest.mark.parametrize(
    "extra, word",
    [(["--no-plot", "--plot", "a.png"], "exclude"), (["--plot", ""], "empty"), (["--plot", "a.txt"], "txt")],
)
def test_contradictory_or_empty_plot_options_are_usage_errors(extra, word, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run([*QUIET, *extra], capsys)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and "--plot" in err and word in err
    assert list(tmp_path.iterdir()) == []  # nothing written, not even the default figure


def test_plan_plot_into_a_directory(tmp_path, capsys):
    code, out, err = run(["plan", "--json", "--plot", str(tmp_path)], capsys)
    assert code == 0, err
    assert json.loads(out)["plot"] == str(tmp_path / "paths.png")
    assert (tmp_path / "paths.png").read_bytes()[:8] == PNG_SIGNATURE


# ----------------------------------------------------- aes plan: no path


@pytest.mark.parametrize(
    "options, reason",
    [
        (["--speed-mps", "1"], "speed too low"),
        (["--road-curvature-per-m", "0.4"], "road too curved"),
        (["--left-limit-m", "0.5", "--right-limit-m", "-0.5"], "no room"),
    ],
)
def test_plan_without_a_feasible_path_says_why(options, reason, capsys):
    code, out, err = run(["plan", *options], capsys)
    assert code == 0, err
    assert "0 left and 0 right paths" in out
    assert reason in out
    code, out, err = run(["plan", "--json", *options], capsys)
    document = json.loads(out)
    assert document["paths"] == [] and reason in document["no_path_reason"]


def test_plan_with_paths_gives_no_reason(capsys):
    code, out, _ = run(["plan", "--json"], capsys)
    document = json.loads(out)
    assert document["paths"] and document["no_path_reason"] is None
    assert "no path" not in run(["plan"], capsys)[1]


# ------------------------------------------------- dropped sensed targets


def crowded_scenario(tmp_path: Path, extra_targets: int) -> Path:
    """vru-no-threat with `extra_targets` people standing beside the road,
    all inside the sensor range and field of view."""
    text = aes.Scenario.from_catalog("vru-no-threat").toml
    blocks = []
    for i in range(extra_targets):
        blocks.append(
            f'\n[[targets]]\nlabel = "bystander{i}"\nkind = "pedestrian"\n'
            f"s_m = {-10.0 + 2.0 * i}\nd_m = {4.6 if i % 2 else -1.6}\n"
        )
    path = tmp_path / f"crowd{extra_targets}.toml"
    path.write_text(text + "".join(blocks))
    return path


def test_more_than_capacity_targets_are_reported_dropped(tmp_path, capsys):
    crowd = crowded_scenario(tmp_path, aes.Target.MAX_TARGETS + 3)
    code, out, err = run(["simulate", str(crowd), "--no-baseline", "--no-plot"], capsys)
    assert code == 0, err
    assert "dropped" in out and str(aes.Target.MAX_TARGETS) in out
    code, out, err = run(["simulate", str(crowd), "--no-baseline", "--json"], capsys)
    document = json.loads(out)
    assert document["dropped_targets_max"] >= 1 and document["dropped_target_cycles"] >= 1


def test_within_capacity_nothing_is_reported_dropped(tmp_path, capsys):
    crowd = crowded_scenario(tmp_path, aes.Target.MAX_TARGETS - 2)  # 15 with the walker
    code, out, err = run(["simulate", str(crowd), "--no-baseline", "--no-plot"], capsys)
    assert code == 0, err
    assert "dropped" not in out
    document = json.loads(run(["simulate", str(crowd), "--no-baseline", "--json"], capsys)[1])
    assert document["dropped_targets_max"] == 0


# --------------------------------------------- python -m aes, --show


def test_python_dash_m_aes_is_the_command_line():
    out = subprocess.run([sys.executable, "-m", "aes", "--version"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == f"aes {aes.__version__}"
    out = subprocess.run([sys.executable, "-m", "aes", "scenarios", "--json"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and json.loads(out.stdout)["default"] == "vru-crossing"


@pytest.mark.parametrize("name", [n for n, _ in aes.scenarios()])
def test_scenarios_show_prints_a_template_that_gives_the_scenario(name, capsys):
    code, out, err = run(["scenarios", "--show", name], capsys)
    assert code == 0, err
    again = aes.Scenario.from_toml_str(out, file="template.toml")
    assert again.to_dict() == aes.Scenario.from_catalog(name).to_dict()


def test_scenarios_show_unknown_name_is_a_usage_error(capsys):
    code, out, err = run(["scenarios", "--show", "no-such-scenario"], capsys)
    assert code == 2 and out == ""
    assert "no-such-scenario" in err and "vru-crossing" in err


# ------------------------------------------------ --fail-on-collision


def test_fail_on_collision_sets_the_exit_status(capsys):
    # Braking only cannot avoid the crossing pedestrian (docs/results.md).
    crash = ["simulate", "vru-crossing", "--mode", "braking", "--no-baseline", "--json"]
    code, out, _ = run(crash, capsys)
    assert code == 0 and json.loads(out)["collision"] is True
    code, out, _ = run([*crash, "--fail-on-collision"], capsys)
    assert code == EXIT_COLLISION
    assert json.loads(out)["collision"] is True  # the document is still printed
    code, out, _ = run([*QUIET, "--json", "--fail-on-collision"], capsys)
    assert code == 0 and json.loads(out)["collision"] is False


# ------------------------------------------------------ progress line


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_line_on_a_terminal_only_after_the_delay():
    tty = _Tty()
    with _Progress("running x", stream=tty, after_s=0.05):
        time.sleep(0.3)
    assert "aes: running x ... " in tty.getvalue()
    assert tty.getvalue().endswith("\r\033[K")  # erased at the end

    quick = _Tty()
    with _Progress("running x", stream=quick, after_s=5.0):
        pass
    assert quick.getvalue() == ""

    pipe = io.StringIO()  # not a terminal
    with _Progress("running x", stream=pipe, after_s=0.0):
        time.sleep(0.2)
    assert pipe.getvalue() == ""

    off = _Tty()
    with _Progress("running x", stream=off, enabled=False, after_s=0.0):
        time.sleep(0.2)
    assert off.getvalue() == ""


# ---------------------------------------------------- JSON rounding


def significant_digits(literal: str) -> int:
    mantissa = literal.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0")
    return len(mantissa.rstrip("0")) if "." in literal else len(mantissa)


def test_json_floats_are_rounded_but_keep_their_value(capsys):
    code, out, _ = run(["simulate", "vru-crossing", "--json"], capsys)
    assert code == 0
    floats = re.findall(r"-?\d+\.\d+(?:[eE][-+]?\d+)?", out)
    assert floats and max(significant_digits(f) for f in floats) <= JSON_DIGITS
    document = json.loads(out)
    exact = aes.simulate("vru-crossing").metrics()
    for key, value in exact.items():
        if isinstance(value, float):
            assert math.isclose(document[key], value, rel_tol=10.0 ** (1 - JSON_DIGITS)), key
    assert set(exact) <= set(document)  # keys unchanged


def test_json_rounding_gives_the_short_form():
    from aes.cli import _dumps

    assert _dumps({"t": 3.0100000000000002, "n": [0.1 + 0.2], "i": 7, "b": True}) == '{"t": 3.01, "n": [0.3], "i": 7, "b": true}'


# ------------------------------------------------ dataframe and CSV


def test_to_dataframe_without_pandas_says_what_to_install(monkeypatch):
    result = aes.simulate("vru-no-threat", baseline=False)
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="pip install pandas"):
        result.to_dataframe()


def test_to_dataframe_has_every_channel():
    pd = pytest.importorskip("pandas")
    result = aes.simulate("vru-no-threat", baseline=False)
    frame = result.to_dataframe()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == result.series.columns
    assert len(frame) == result.series.rows
    np.testing.assert_array_equal(frame["ego.x_m"].to_numpy(), result.series["ego.x_m"])


def test_csv_has_every_channel_exactly(tmp_path, capsys):
    csv = tmp_path / "run.csv"
    code, out, err = run([*QUIET, "--no-plot", "--csv", str(csv)], capsys)
    assert code == 0, err
    assert str(csv) in out
    lines = csv.read_text().splitlines()
    result = aes.simulate("vru-no-threat", baseline=False)
    assert lines[0].split(",") == result.series.columns
    assert len(lines) == 1 + result.series.rows
    table = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    for j, name in enumerate(result.series.columns):
        np.testing.assert_array_equal(table[:, j], result.series[name])  # NaN == NaN here


def test_csv_with_compare_modes_is_a_usage_error(tmp_path, capsys):
    code, _, err = run(["simulate", "--compare-modes", "--csv", str(tmp_path / "x.csv")], capsys)
    assert code == 2 and "--csv" in err
