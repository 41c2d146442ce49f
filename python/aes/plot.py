"""Top-view plots of evasive path sets, plain or evaluated (rejected by the
drivable space, rejected by a collision, feasible, selected).

Uses Matplotlib's object-oriented API with the Agg canvas only (no
``pyplot``, no global backend switch), so it imports and renders without a
display and leaves an interactive session's backend alone.

Frame: the road-aligned frame at t0 of the path set (x along the road
tangent, y to the left, metres). The drivable limits are lines of constant
Frenet offset d from the road reference line through the ego; on a road of
constant curvature they are arcs.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from aes._core import DrivableSpace, Path, PathEvaluation, Target, Vehicle

__all__ = [
    "CATEGORY_STYLE",
    "body_outline_xy",
    "box_outline_xy",
    "classify_paths",
    "road_to_xy",
    "plot_evaluated_path_set",
    "plot_path_set",
    "save_evaluated_path_set_png",
    "save_path_set_png",
]

#: Sampling step used to draw the paths, s.
DRAW_DT_S = 0.02


def road_to_xy(
    s_m: NDArray[np.float64], d_m: NDArray[np.float64] | float, road_curvature_per_m: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Cartesian (x, y) of Frenet points (s, d) on a road of constant curvature.

    The reference line starts at the origin along +x and turns with curvature
    κ (positive to the left): its centre of curvature is (0, 1/κ), and a point
    at offset d lies at radius 1/κ − d from it. κ = 0 gives (s, d).
    """
    s = np.asarray(s_m, dtype=np.float64)
    d = np.broadcast_to(np.asarray(d_m, dtype=np.float64), s.shape)
    k = float(road_curvature_per_m)
    if abs(k) < 1e-12:
        return s.copy(), d.copy()
    phi = k * s
    radius = 1.0 / k - d
    return radius * np.sin(phi), 1.0 / k - radius * np.cos(phi)


def box_outline_xy(x_m: float, y_m: float, heading_rad: float, length_m: float, width_m: float) -> NDArray[np.float64]:
    """Closed outline (5, 2) of a box centred at (x, y) with the given heading
    and full length and width."""
    hl, hw = 0.5 * length_m, 0.5 * width_m
    local = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw], [hl, hw]], dtype=np.float64)
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    outline: NDArray[np.float64] = local @ np.array([[c, s], [-s, c]]) + np.array([x_m, y_m])
    return outline


def body_outline_xy(
    vehicle: Vehicle, x_m: float, y_m: float, heading_rad: float
) -> NDArray[np.float64]:
    """Closed outline (5, 2) of the body rectangle with its CoG at (x, y).

    The rectangle spans ``cog_to_rear_bumper_m`` … ``cog_to_front_bumper_m``
    along the heading and ±``width_m``/2 across it.
    """
    front = vehicle.cog_to_front_bumper_m
    rear = vehicle.cog_to_rear_bumper_m
    half = 0.5 * vehicle.width_m
    local = np.array(
        [[front, half], [rear, half], [rear, -half], [front, -half], [front, half]],
        dtype=np.float64,
    )
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    rotation = np.array([[c, -s], [s, c]])
    outline: NDArray[np.float64] = local @ rotation.T + np.array([x_m, y_m])
    return outline


def plot_path_set(
    ax: Axes,
    paths: Sequence[Path],
    vehicle: Vehicle,
    *,
    left_limit_m: float,
    right_limit_m: float,
    road_curvature_per_m: float = 0.0,
    dt_s: float = DRAW_DT_S,
) -> None:
    """Draws the drivable limits, every path and the ego body at t0 on ``ax``.

    Left paths are drawn in blues, right paths in reds (darker = wider), each
    path's t8 (end of the evasion) as a dot, and the ego body outline at t0
    together with its outline at t9 on the widest path of each side.
    """
    samples = [p.sample(dt_s) for p in paths]
    s_end = max((float(np.max(smp.s)) for smp in samples), default=50.0)
    s_grid = np.linspace(min(-5.0, -vehicle.length_m), s_end + 5.0, 400)

    for d, label in ((left_limit_m, "drivable limits"), (right_limit_m, None)):
        x, y = road_to_xy(s_grid, d, road_curvature_per_m)
        ax.plot(x, y, color="black", linewidth=2.0, label=label)
    x, y = road_to_xy(s_grid, 0.0, road_curvature_per_m)
    ax.plot(x, y, color="grey", linewidth=0.8, linestyle="--", label="road reference line")

    for side, cmap_name in (("left", "Blues"), ("right", "Reds")):
        chosen = [(p, smp) for p, smp in zip(paths, samples) if p.side == side]
        if not chosen:
            continue
        cmap = _colormap(cmap_name)
        reach = [abs(p.max_lateral_offset_m) for p, _ in chosen]
        order = np.argsort(reach)
        for rank, index in enumerate(order):
            path, smp = chosen[int(index)]
            shade = 0.35 + 0.6 * (rank + 1) / len(chosen)
            label = f"{side} paths ({len(chosen)})" if rank == len(chosen) - 1 else None
            ax.plot(smp.x, smp.y, color=cmap(shade), linewidth=1.2, label=label)
            t8 = path.sample_at(path.t8_s)
            ax.plot(t8.x, t8.y, "o", color=cmap(shade), markersize=3)
        widest, widest_smp = chosen[int(order[-1])]
        end = body_outline_xy(
            vehicle, float(widest_smp.x[-1]), float(widest_smp.y[-1]), float(widest_smp.heading[-1])
        )
        ax.plot(
            end[:, 0],
            end[:, 1],
            color=cmap(0.95),
            linewidth=1.0,
            linestyle=":",
            label=f"body at t9, widest {side} path",
        )

    heading0 = paths[0].initial_heading_rad if paths else 0.0
    body = body_outline_xy(vehicle, 0.0, 0.0, heading0)
    ax.fill(body[:, 0], body[:, 1], facecolor="0.85", edgecolor="black", label="ego body at t0")
    ax.plot([], [], "o", color="0.4", markersize=3, label="t8 (end of evasion)")

    ax.set_xlabel("x along the road at t0 [m]")
    ax.set_ylabel("y, left positive [m] (stretched)")
    ax.grid(True, linewidth=0.3)
    # Outside the axes, right of them: never over the ego or the paths.
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize="small")


def save_path_set_png(
    filename: str | os.PathLike[str],
    paths: Sequence[Path],
    vehicle: Vehicle,
    *,
    left_limit_m: float,
    right_limit_m: float,
    road_curvature_per_m: float = 0.0,
    title: str | None = None,
) -> None:
    """Renders :func:`plot_path_set` to a PNG file (Agg canvas, 150 dpi).

    The y axis is stretched (not equal aspect): the paths are tens of metres
    long and a few metres wide.
    """
    figure = _figure()
    ax = figure.add_subplot(1, 1, 1)
    plot_path_set(
        ax,
        paths,
        vehicle,
        left_limit_m=left_limit_m,
        right_limit_m=right_limit_m,
        road_curvature_per_m=road_curvature_per_m,
    )
    if title:
        ax.set_title(title, fontsize="medium")
    figure.tight_layout()
    figure.savefig(os.fspath(filename), dpi=150)


#: Line style of each path category of :func:`plot_evaluated_path_set`:
#: (colour, line style, line width, legend label).
CATEGORY_STYLE: dict[str, tuple[str, str, float, str]] = {
    "feasible": ("tab:green", "-", 1.0, "feasible"),
    "drivable": ("tab:orange", "--", 1.0, "rejected: leaves the drivable space"),
    "collision": ("tab:red", ":", 1.2, "rejected: collision"),
    "selected": ("tab:blue", "-", 2.8, "selected"),
}


def classify_paths(evaluations: Sequence[PathEvaluation], selected: int | None) -> list[str]:
    """The category of each path: ``"selected"``, ``"feasible"``, or its
    rejection reason (``"drivable"``, ``"collision"``)."""
    out = []
    for i, e in enumerate(evaluations):
        if i == selected:
            out.append("selected")
        elif e.feasible:
            out.append("feasible")
        else:
            out.append(e.reason)
    return out


def plot_evaluated_path_set(
    ax: Axes,
    paths: Sequence[Path],
    evaluations: Sequence[PathEvaluation],
    vehicle: Vehicle,
    *,
    drivable: DrivableSpace,
    targets: Sequence[Target] = (),
    selected: int | None | str = "auto",
    dt_s: float = DRAW_DT_S,
) -> list[str]:
    """Draws an evaluated path set on ``ax`` and returns each path's category.

    Every path is coloured by its category (:data:`CATEGORY_STYLE`): the
    selected one (``selected``; ``"auto"`` = :func:`aes.select_path` of the
    evaluations, None = none), the other feasible ones, those rejected by the
    drivable space (an ``x`` marks the first exit time) and those rejected by
    a collision (a dot marks the first collision time). Also drawn: the
    drivable limits and the blocked parts of the strips (grey), the targets
    as boxes at t0 (filled) and at their predicted poses every second up to
    the longest path (dotted), and the ego body at t0.

    Frame: the road-aligned frame at t0 of the paths (the frame of
    :func:`aes.evaluate_paths`). Each path's line has ``gid`` ``"path-<i>"``.

    Raises:
        ValueError: ``paths`` and ``evaluations`` differ in length.
    """
    from aes._core import select_path

    if len(paths) != len(evaluations):
        raise ValueError(f"evaluations: {len(evaluations)} for {len(paths)} paths")
    chosen = select_path(evaluations) if selected == "auto" else selected
    if chosen is not None and not isinstance(chosen, int):
        raise TypeError(f"selected: expected an int, None or 'auto', got {type(chosen).__name__}")
    categories = classify_paths(evaluations, chosen)
    kappa = drivable.road_curvature_per_m

    s_lo, s_hi = -drivable.REAR_EXTENT_M, drivable.length_m
    s_grid = np.linspace(s_lo, s_hi, 400)
    for d, label in ((drivable.left_limit_m, "drivable limits"), (drivable.right_limit_m, None)):
        x, y = road_to_xy(s_grid, d, kappa)
        ax.plot(x, y, color="black", linewidth=2.0, label=label)
    blocked_label: str | None = "blocked"
    for d_lo, d_hi, free in drivable.strips:
        edges = [s_lo, *[v for interval in free for v in interval], s_hi]
        for a, b in zip(edges[0::2], edges[1::2]):
            if b - a <= 1e-9:
                continue
            s = np.linspace(a, b, 16)
            xl, yl = road_to_xy(s, d_lo, kappa)
            xh, yh = road_to_xy(s[::-1], d_hi, kappa)
            ax.fill(np.concatenate([xl, xh]), np.concatenate([yl, yh]), color="0.6", alpha=0.6, linewidth=0, label=blocked_label)
            blocked_label = None

    order = sorted(range(len(paths)), key=lambda i: categories[i] == "selected")  # selected on top
    labelled: set[str] = set()
    horizon = 0.0
    for i in order:
        path, evaluation, category = paths[i], evaluations[i], categories[i]
        color, style, width, label = CATEGORY_STYLE[category]
        smp = path.sample(dt_s)
        horizon = max(horizon, path.duration_s)
        (line,) = ax.plot(smp.x, smp.y, color=color, linestyle=style, linewidth=width, label=None if category in labelled else label)
        line.set_gid(f"path-{i}")
        labelled.add(category)
        for time_s, marker in ((evaluation.collision_time_s, "o"), (evaluation.drivable_exit_time_s, "x")):
            if time_s is not None and category != "selected":
                at = path.sample_at(time_s)
                ax.plot(at.x, at.y, marker, color=color, markersize=4)

    for k, target in enumerate(targets):
        tx, ty, th = target.pose_at(0.0)
        outline = box_outline_xy(tx, ty, th, target.length_m, target.width_m)
        ax.fill(outline[:, 0], outline[:, 1], facecolor="tab:purple", edgecolor="black", alpha=0.8, label="targets at t0" if k == 0 else None)
        for t in np.arange(1.0, horizon + 1e-9, 1.0):
            tx, ty, th = target.pose_at(float(t))
            outline = box_outline_xy(tx, ty, th, target.length_m, target.width_m)
            ax.plot(outline[:, 0], outline[:, 1], color="tab:purple", linestyle=":", linewidth=0.8)

    heading0 = paths[0].initial_heading_rad if paths else 0.0
    body = body_outline_xy(vehicle, 0.0, 0.0, heading0)
    ax.fill(body[:, 0], body[:, 1], facecolor="0.85", edgecolor="black", label="ego body at t0")
    ax.set_xlabel("x along the road at t0 [m]")
    ax.set_ylabel("y, left positive [m] (stretched)")
    ax.grid(True, linewidth=0.3)
    # Outside the axes, right of them: never over the ego or the paths.
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize="small")
    return categories


def save_evaluated_path_set_png(
    filename: str | os.PathLike[str],
    paths: Sequence[Path],
    evaluations: Sequence[PathEvaluation],
    vehicle: Vehicle,
    *,
    drivable: DrivableSpace,
    targets: Sequence[Target] = (),
    selected: int | None | str = "auto",
    title: str | None = None,
) -> list[str]:
    """Renders :func:`plot_evaluated_path_set` to a PNG file (Agg canvas,
    150 dpi) and returns the path categories."""
    figure = _figure()
    ax = figure.add_subplot(1, 1, 1)
    categories = plot_evaluated_path_set(ax, paths, evaluations, vehicle, drivable=drivable, targets=targets, selected=selected)
    if title:
        ax.set_title(title, fontsize="medium")
    figure.tight_layout()
    figure.savefig(os.fspath(filename), dpi=150)
    return categories


def _figure() -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(11.0, 5.0))
    FigureCanvasAgg(figure)
    return figure


def _colormap(name: str):  # type: ignore[no-untyped-def]
    from matplotlib import colormaps

    return colormaps[name]
