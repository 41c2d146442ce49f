"""The documentation says what the code does (issue 15, item 8): the
README's "Python in a minute" runs and passes `mypy --strict`, and
docs/scenarios.md lists the catalog as it is."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

import aes

ROOT = Path(__file__).resolve().parent.parent
NUMBER_WORDS = {w: n for n, w in enumerate("zero one two three four five six seven eight nine ten eleven twelve".split())}


def readme_python_block() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Python in a minute", 1)[1]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match, "no python block under 'Python in a minute'"
    return match.group(1)


@pytest.fixture()
def readme_script(tmp_path) -> Path:
    script = tmp_path / "python_in_a_minute.py"
    script.write_text(readme_python_block(), encoding="utf-8")
    return script


def test_readme_python_block_runs(readme_script):
    out = subprocess.run([sys.executable, str(readme_script)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip()


def test_readme_python_block_passes_mypy_strict(readme_script):
    pytest.importorskip("mypy", reason="mypy is not installed (pip install '.[test]')")
    out = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", "--cache-dir", str(readme_script.parent / ".mypy"), str(readme_script)],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=readme_script.parent,  # the installed package, not python/ of the checkout
    )
    assert out.returncode == 0, out.stdout + out.stderr


def test_scenarios_md_counts_and_lists_the_catalog():
    text = (ROOT / "docs" / "scenarios.md").read_text(encoding="utf-8")
    names = [n for n, _ in aes.scenarios()]
    count = re.search(r"ships (\w+) of them", text)
    assert count and NUMBER_WORDS[count.group(1)] == len(names)
    table = text.split("## The catalog", 1)[1]
    listed = re.findall(r"^\| `([a-z0-9-]+)`", table, re.M)
    assert sorted(listed) == sorted(names)


def test_a_description_that_says_like_x_shares_x_s_road_and_obstacles():
    """A catalog description "Like <name>, but ..." (the TOML's and the
    docs table's) names a scenario with the same road and static obstacles."""
    catalog = dict(aes.scenarios())
    table = (ROOT / "docs" / "scenarios.md").read_text(encoding="utf-8").split("## The catalog", 1)[1]
    rows = dict(re.findall(r"^\| `([a-z0-9-]+)`[^|]*\| (.*) \|$", table, re.M))
    checked = 0
    for name in catalog:
        for text in (catalog[name], rows.get(name, "")):
            like = re.match(r"Like `?([a-z0-9-]+)`?", text)
            if not like:
                continue
            other = like.group(1)
            assert other in catalog, (name, other)
            a, b = aes.Scenario.from_catalog(name), aes.Scenario.from_catalog(other)
            assert a.road == b.road, (name, other)
            assert [(o["s_m"], o["d_m"]) for o in a.obstacles] == [(o["s_m"], o["d_m"]) for o in b.obstacles], (name, other)
            checked += 1
    assert checked >= 1
