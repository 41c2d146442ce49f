"""Figures of a sweep (``aes.sweep``; matplotlib's Agg canvas, no pyplot).

- :func:`plot_outcome_heatmap`: the AES system's avoidance rate over two
  parameters (the mean over the runs of each cell; cells binned when a
  parameter has many values);
- :func:`plot_impact_histograms`: impact speeds of the AES system and of
  AEB-only, over the runs where that system collides;
- :func:`plot_avoidance_vs`: avoidance rate of both systems against one
  parameter, with the Wilson interval of each bin.

:func:`save_sweep_plots` writes all of them to a directory.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import numpy as np

from aes.sweeps import _impact, _truthy, parameter_columns, wilson_interval

if TYPE_CHECKING:  # pragma: no cover - typing only
    import pandas as pd
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: At most this many bins per axis for a parameter with more values.
MAX_BINS = 12


def _new_figure(width: float, height: float) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height))
    FigureCanvasAgg(figure)
    return figure


def _usable(df: pd.DataFrame) -> pd.DataFrame:
    ok = df[~df["error"].map(lambda v: isinstance(v, str))] if "error" in df.columns else df
    if "threat" in ok.columns:
        ok = ok[_truthy(ok["threat"])]
    return ok


def _bins(values: Any) -> tuple[np.ndarray, list[str]]:
    """Bin index per row and the bin labels: one bin per value when there
    are few, else MAX_BINS equal-width bins."""
    arr = np.asarray(values)
    unique = sorted(set(arr.tolist()), key=lambda v: (str(type(v)), v))
    if len(unique) <= MAX_BINS or not np.issubdtype(arr.dtype, np.number):
        lookup = {v: k for k, v in enumerate(unique)}
        return np.array([lookup[v] for v in arr.tolist()]), [f"{v:g}" if isinstance(v, float) else str(v) for v in unique]
    edges = np.linspace(float(arr.min()), float(arr.max()), MAX_BINS + 1)
    index = np.clip(np.searchsorted(edges, arr, side="right") - 1, 0, MAX_BINS - 1)
    return index, [f"{0.5 * (edges[k] + edges[k + 1]):.3g}" for k in range(MAX_BINS)]


def plot_outcome_heatmap(ax: Axes, df: pd.DataFrame, x: str, y: str) -> None:
    """Avoidance rate of the AES system per (x, y) cell, threat runs only."""
    ok = _usable(df)
    xi, xl = _bins(ok[x].to_numpy())
    yi, yl = _bins(ok[y].to_numpy())
    avoided = (~_truthy(ok["aes.collision"])).to_numpy(dtype=float)
    total = np.zeros((len(yl), len(xl)))
    hits = np.zeros_like(total)
    np.add.at(total, (yi, xi), 1.0)
    np.add.at(hits, (yi, xi), avoided)
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(total > 0, hits / np.maximum(total, 1), np.nan)
    image = ax.imshow(rate, origin="lower", aspect="auto", vmin=0.0, vmax=1.0, cmap="RdYlGn")
    ax.set_xticks(range(len(xl)), xl, rotation=45, fontsize="small")
    ax.set_yticks(range(len(yl)), yl, fontsize="small")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title("AES system: avoidance rate per cell", fontsize="medium")
    ax.figure.colorbar(image, ax=ax, label="avoided / runs")


def plot_impact_histograms(ax: Axes, df: pd.DataFrame) -> None:
    """Impact speeds of the runs that collide, AES system vs AEB-only."""
    ok = _usable(df)
    data = []
    for system, label in (("aes", "AES system"), ("aeb", "AEB only")):
        hit = _truthy(ok[f"{system}.collision"]).to_numpy()
        data.append((label, _impact(ok, system).to_numpy(dtype=float)[hit]))
    top = max([float(d.max()) for _, d in data if d.size] + [1.0])
    edges = np.linspace(0.0, top, 21)
    for label, values in data:
        ax.hist(values, bins=edges, alpha=0.55, label=f"{label} ({values.size} collisions of {len(ok)})")
    ax.set_xlabel("impact speed [m/s]")
    ax.set_ylabel("runs")
    ax.legend(fontsize="small")
    ax.set_title("impact speed of the runs with a collision", fontsize="medium")


def plot_avoidance_vs(ax: Axes, df: pd.DataFrame, parameter: str, confidence: float = 0.95) -> None:
    """Avoidance rate of both systems per bin of ``parameter``, with the
    Wilson interval of each bin."""
    ok = _usable(df)
    index, labels = _bins(ok[parameter].to_numpy())
    xs = np.arange(len(labels))
    for offset, (system, label) in zip((-0.08, 0.08), (("aes", "AES system"), ("aeb", "AEB only"))):
        avoided = (~_truthy(ok[f"{system}.collision"])).to_numpy()
        rate, lo, hi = [], [], []
        for k in range(len(labels)):
            sel = index == k
            n, a = int(sel.sum()), int(avoided[sel].sum())
            low, high = wilson_interval(a, n, confidence)
            rate.append(a / n if n else np.nan)
            lo.append(low)
            hi.append(high)
        r = np.array(rate)
        ax.errorbar(
            xs + offset, r, yerr=[r - np.array(lo), np.array(hi) - r], marker="o", capsize=3, label=label
        )
    ax.set_xticks(xs, labels, rotation=45, fontsize="small")
    ax.set_xlabel(parameter)
    ax.set_ylabel("avoidance rate")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(fontsize="small")
    ax.set_title(f"avoidance rate vs {parameter} ({int(round(100 * confidence))} % Wilson)", fontsize="medium")


def _slug(text: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in text).strip("_")


def save_sweep_plots(directory: str | os.PathLike[str], df: pd.DataFrame, *, dpi: int = 100) -> list[str]:
    """Writes the figures of ``df`` to ``directory`` (created): the impact
    histograms, avoidance vs every parameter that takes more than one value
    and, with two or more such parameters, the heatmap over the first two
    (a variation file's constant parameters, ``osc.Scenario_ID``, give
    none). Returns the files."""
    os.makedirs(directory, exist_ok=True)
    written: list[str] = []

    def save(figure: Figure, name: str) -> None:
        path = os.path.join(os.fspath(directory), name)
        figure.tight_layout()
        figure.savefig(path, dpi=dpi)
        written.append(path)

    if not len(_usable(df)) or "aes.collision" not in df.columns:
        return written
    figure = _new_figure(7.0, 4.5)
    plot_impact_histograms(figure.add_subplot(1, 1, 1), df)
    save(figure, "impact_speed.png")
    usable = _usable(df)
    params = [p for p in parameter_columns(df) if usable[p].nunique(dropna=False) > 1]
    for p in params:
        figure = _new_figure(7.0, 4.5)
        plot_avoidance_vs(figure.add_subplot(1, 1, 1), df, p)
        save(figure, f"avoidance_vs_{_slug(p)}.png")
    if len(params) >= 2:
        figure = _new_figure(7.5, 6.0)
        plot_outcome_heatmap(figure.add_subplot(1, 1, 1), df, params[0], params[1])
        save(figure, f"heatmap_{_slug(params[0])}_{_slug(params[1])}.png")
    return written
