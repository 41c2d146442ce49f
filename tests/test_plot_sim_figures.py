"""The closed-loop figures compare and read well (issue 15, item 9): one
lateral stretch for every top view, time labels clear of the paths, no
blank band, time axes that say where they start, a speed / acceleration
panel with the AEB-only car overlaid, the replanned paths drawn, no empty
error panels, and the `aes plan` legend clear of the ego."""

from __future__ import annotations

import numpy as np
import pytest

import aes
from aes import plot_sim

matplotlib = pytest.importorskip("matplotlib")
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.text import Text  # noqa: E402


@pytest.fixture(scope="module")
def runs() -> dict[str, aes.SimulationResult]:
    return {name: aes.simulate(name) for name in ("vru-crossing", "vru-replan", "vru-no-threat", "lane-change-65-combined")}


def top_view(result: aes.SimulationResult):
    figure = plot_sim._new_figure(12.0, 6.0)
    ax = figure.add_subplot(1, 1, 1)
    plot_sim.plot_top_view(ax, result)
    figure.subplots_adjust(left=0.07, right=0.98, top=0.93, bottom=0.27)
    figure.canvas.draw()
    return figure, ax


def test_every_top_view_has_the_same_lateral_stretch(runs):
    aspects = set()
    for result in runs.values():
        _, ax = top_view(result)
        aspects.add(ax.get_aspect())
        assert f"×{plot_sim.TOP_VIEW_LATERAL_SCALE:.1f}" in ax.get_ylabel()
    assert aspects == {plot_sim.TOP_VIEW_LATERAL_SCALE}


@pytest.mark.parametrize("name", ["vru-crossing", "vru-replan"])
def test_target_time_labels_do_not_cover_any_path(runs, name):
    figure, ax = top_view(runs[name])
    renderer = figure.canvas.get_renderer()
    orange = to_rgba("tab:orange")
    labels = [t for t in ax.texts if t.get_text().endswith(" s") and to_rgba(t.get_color()) == orange]
    assert len(labels) >= 3
    boxes = [Text.get_window_extent(t, renderer) for t in labels]  # the text, not its leader
    for a in range(len(boxes)):  # nor each other
        for b in range(a + 1, len(boxes)):
            assert not boxes[a].overlaps(boxes[b]), (labels[a].get_text(), labels[b].get_text())
    for line in ax.lines:
        if to_rgba(line.get_color()) == orange:
            continue  # the target's own boxes
        xy = ax.transData.transform(np.column_stack(line.get_data()).astype(float))
        for text, box in zip(labels, boxes):
            inside = (xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1) & (xy[:, 1] >= box.y0) & (xy[:, 1] <= box.y1)
            assert not inside.any(), (text.get_text(), line.get_label())


@pytest.mark.parametrize("name", ["vru-crossing", "vru-no-threat", "lane-change-65-combined"])
def test_top_view_fills_its_place_in_the_figure_set(runs, name):
    figure = plot_sim.figure_set(runs[name])
    figure.canvas.draw()
    top = figure.axes[0]
    active, original = top.get_position(), top.get_position(original=True)
    assert active.height == pytest.approx(original.height, rel=1e-6)
    assert active.width == pytest.approx(original.width, rel=1e-6)


def test_time_axes_say_where_they_start(runs):
    for result in runs.values():
        figure = plot_sim.figure_set(result)
        bottom = figure.axes[-1]
        start = bottom.get_xlim()[0]
        label = bottom.get_xlabel()
        assert "since the start of the run" in label
        if start > float(result.time_s[0]) + 1e-9:
            assert f"shown from {start:.2f} s" in label


def test_dynamics_panel_overlays_the_aeb_only_car(runs):
    result = runs["vru-crossing"]
    figure = plot_sim.figure_set(result)
    by_label = {ax.get_ylabel(): ax for ax in figure.axes}
    speed = by_label["speed [m/s]"]
    lines = {line.get_label(): line for line in speed.lines}
    assert {"AES", "AEB only"} <= set(lines)
    # The AEB-only car brakes harder than the evading AES: lower speed at its end.
    aes_v = np.asarray(lines["AES"].get_ydata(), float)
    aeb_v = np.asarray(lines["AEB only"].get_ydata(), float)
    assert aeb_v.min() < aes_v.min()
    accel = by_label["acceleration [m/s²]"]
    names = {line.get_label() for line in accel.lines}
    assert {"deceleration −a_x, AES", "lateral acceleration a_y, AES", "deceleration −a_x, AEB only"} <= names
    assert any(label.startswith("distance to the") for label in by_label)


def test_replan_top_view_draws_the_replanned_paths(runs):
    result = runs["vru-replan"]
    replans = [p for p in result.plans if p.kind == "replan"]
    assert replans
    _, ax = top_view(result)
    labels = [line.get_label() for line in ax.lines]
    for p in replans:
        assert f"path selected at the replan (t = {p.time_s:.2f} s)" in labels


def test_no_threat_figure_has_no_empty_panels(runs):
    result = runs["vru-no-threat"]
    assert result.activation_time_s is None
    figure = plot_sim.figure_set(result)
    for ax in figure.axes:
        if not ax.axison:
            continue  # the legend band
        assert "y_e" not in ax.get_ylabel() and "ψ_e" not in ax.get_ylabel()
        finite = [np.isfinite(np.asarray(line.get_ydata(), float)).any() for line in ax.lines if len(line.get_ydata())]
        assert any(finite), ax.get_ylabel() or ax.get_title()


def test_plan_legend_does_not_cover_the_ego():
    from aes.plot import _figure, plot_path_set

    car, tuning = aes.Vehicle.passenger_car(), aes.Tuning()
    paths = aes.plan_paths(car, tuning, speed_mps=20.0, left_limit_m=3.5, right_limit_m=-1.5)
    figure = _figure()
    ax = figure.add_subplot(1, 1, 1)
    plot_path_set(ax, paths, car, left_limit_m=3.5, right_limit_m=-1.5)
    figure.tight_layout()
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    legend = ax.get_legend().get_window_extent(renderer)
    ego = [p for p in ax.patches if p.get_label() == "ego body at t0"][0].get_window_extent(renderer)
    assert not legend.overlaps(ego)
