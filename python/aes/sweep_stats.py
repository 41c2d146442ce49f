"""The statistics of a sweep's DataFrame: :func:`sweep_summary` (avoidance
rates with Wilson intervals, impact-speed reduction, interventions, the
worst runs), :func:`format_summary`, :func:`wilson_interval` and
:func:`parameter_columns` (re-exported by :mod:`aes.sweeps`, where the
columns are documented).
"""

from __future__ import annotations

import math
import shlex
from collections.abc import Mapping
from statistics import NormalDist
from typing import TYPE_CHECKING, Any

import numpy as np

from aes.distributions import _native
from aes.sweep_sources import OSC_PREFIX, osc_value_text

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["BOOKKEEPING_COLUMNS", "METRIC_PREFIXES", "format_summary", "parameter_columns", "sweep_summary", "wilson_interval"]

#: Columns of a sweep's rows that are neither parameters nor metrics (the
#: two after ``seed`` only in a sweep of a variation file).
BOOKKEEPING_COLUMNS = ("run", "seed", "variation_point", "scenario_file", "error", "threat")
#: Prefixes of the metric columns: the AES run, the AEB-only baseline.
METRIC_PREFIXES = ("aes.", "aeb.")


def parameter_columns(df: pd.DataFrame) -> list[str]:
    """The parameter columns of a sweep's DataFrame (field paths, and the
    ``osc.<Name>`` OpenSCENARIO parameters of a variation file's points)."""
    return [
        c
        for c in df.columns
        if c not in BOOKKEEPING_COLUMNS and not any(str(c).startswith(p) for p in METRIC_PREFIXES)
    ]


# -------------------------------------------------------------- statistics


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (Wilson 1927):
    (p̂ + z²/2n ± z·√(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n), z the two-sided
    normal quantile of ``confidence``. (nan, nan) for zero trials."""
    if trials < 0 or not 0 <= successes <= trials:
        raise ValueError(f"wilson_interval: need 0 <= successes <= trials, got {successes}, {trials}")
    if not 0 < confidence < 1:
        raise ValueError(f"confidence: must be in (0, 1), got {confidence}")
    if trials == 0:
        return (math.nan, math.nan)
    z = NormalDist().inv_cdf(0.5 + confidence / 2)
    n = trials
    p = successes / n
    centre = p + z * z / (2 * n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    denom = 1 + z * z / n
    return (max(0.0, (centre - half) / denom), min(1.0, (centre + half) / denom))


def _rate(successes: int, trials: int, confidence: float) -> dict[str, Any]:
    lo, hi = wilson_interval(successes, trials, confidence)
    return {
        "count": successes,
        "runs": trials,
        "rate": successes / trials if trials else None,
        "interval": [lo, hi] if trials else None,
    }


def _truthy(series: Any) -> Any:
    return series.map(lambda v: bool(v) if v is not None and v == v else False)


def _impact(df: pd.DataFrame, system: str) -> Any:
    """Impact speed of ``system``'s run, 0 where it did not collide."""
    speed = df[f"{system}.impact_speed_mps"].astype(float)
    return speed.where(_truthy(df[f"{system}.collision"]), 0.0).fillna(0.0)


def _interventions(df: pd.DataFrame, system: str) -> dict[str, int]:
    col = f"{system}.intervention"
    if col in df.columns:
        words = df[col].map(lambda v: "none" if v is None or v != v else str(v))
    elif f"{system}.activated" in df.columns:
        activated = _truthy(df[f"{system}.activated"])
        if system == "aes" and "aes.evasion_side" in df.columns:
            side = df["aes.evasion_side"]
            words = [
                ("evade_" + str(s) if isinstance(s, str) else "brake") if a else "none"
                for a, s in zip(activated, side)
            ]
        else:
            words = ["brake" if a else "none" for a in activated]
        import pandas as pd

        words = pd.Series(words, index=df.index)
    else:
        return {}
    counts = words.value_counts()
    return {str(k): int(v) for k, v in sorted(counts.items())}


def sweep_summary(
    df: pd.DataFrame, *, confidence: float = 0.95, worst: int = 5, scenario: str | None = None
) -> dict[str, Any]:
    """The statistics of a sweep (JSON types only):

    - ``runs``, ``errors`` (runs that raised; left out of everything below),
      ``threats`` (runs whose car without intervention collides; all runs
      count as threats without a ``threat`` column);
    - ``avoidance``: for ``aes`` and ``aeb``, runs without a collision among
      the threat runs: ``count``, ``runs``, ``rate`` and the Wilson
      ``interval`` at ``confidence``;
    - ``impact_speed_reduction_mps``: AEB-only minus AES impact speed (0
      without a collision) over the runs where either collides: ``runs``,
      ``mean``, ``min``, ``p05``, ``median``, ``p95``, ``max``;
    - ``interventions``: counts by type for ``aes`` and ``aeb`` (the
      ``intervention`` metric when the simulator reports it, else derived:
      ``evade_left``/``evade_right`` for an AES evasion, ``brake``,
      ``none``);
    - ``false_interventions``: AES activations on the non-threat runs
      (``count``, ``runs``, ``rate``, ``interval``); None without such runs;
    - ``worst``: up to ``worst`` runs, AES collisions by impact speed first,
      then the closest calls: ``run``, ``seed``, the parameters, the AES
      and AEB outcome, and the ``aes simulate`` command that re-runs it
      (when ``scenario`` names the scenario as the command line takes it).
    """
    if not 0 < confidence < 1:
        raise ValueError(f"confidence: must be in (0, 1), got {confidence}")
    params = parameter_columns(df)
    has_error = df["error"].map(lambda v: isinstance(v, str)) if "error" in df.columns else None
    ok = df[~has_error] if has_error is not None else df
    threat = _truthy(ok["threat"]) if "threat" in ok.columns else None
    threats = ok[threat] if threat is not None else ok
    out: dict[str, Any] = {
        "runs": int(len(df)),
        "errors": int(has_error.sum()) if has_error is not None else 0,
        "threats": int(len(threats)),
        "confidence": confidence,
        "parameters": params,
    }
    avoidance = {}
    for system in ("aes", "aeb"):
        col = f"{system}.collision"
        if col in threats.columns:
            avoided = int((~_truthy(threats[col])).sum())
            avoidance[system] = _rate(avoided, int(len(threats)), confidence)
    out["avoidance"] = avoidance
    reduction = None
    if {"aes.collision", "aeb.collision", "aes.impact_speed_mps", "aeb.impact_speed_mps"} <= set(threats.columns):
        hit = _truthy(threats["aes.collision"]) | _truthy(threats["aeb.collision"])
        delta = (_impact(threats, "aeb") - _impact(threats, "aes"))[hit].to_numpy(dtype=float)
        if delta.size:
            reduction = {
                "runs": int(delta.size),
                "mean": float(delta.mean()),
                "min": float(delta.min()),
                "p05": float(np.quantile(delta, 0.05)),
                "median": float(np.median(delta)),
                "p95": float(np.quantile(delta, 0.95)),
                "max": float(delta.max()),
            }
        else:
            reduction = {"runs": 0}
    out["impact_speed_reduction_mps"] = reduction
    out["interventions"] = {s: _interventions(ok, s) for s in ("aes", "aeb")}
    false = None
    if threat is not None and "aes.activated" in ok.columns:
        calm = ok[~threat]
        if len(calm):
            false = _rate(int(_truthy(calm["aes.activated"]).sum()), int(len(calm)), confidence)
    out["false_interventions"] = false
    out["worst"] = _worst(ok, params, worst, scenario)
    return out


def _worst(ok: pd.DataFrame, params: list[str], count: int, scenario: str | None) -> list[dict[str, Any]]:
    if count <= 0 or not len(ok) or "aes.collision" not in ok.columns:
        return []
    collided = _truthy(ok["aes.collision"])
    speed = _impact(ok, "aes")
    dist = ok["aes.min_distance_m"].astype(float).fillna(math.inf) if "aes.min_distance_m" in ok.columns else speed * 0
    order = sorted(
        range(len(ok)),
        key=lambda k: (not collided.iloc[k], -speed.iloc[k], dist.iloc[k], int(ok["run"].iloc[k])),
    )[:count]
    rows = []
    for k in order:
        r = ok.iloc[k]
        item: dict[str, Any] = {"run": int(r["run"]), "seed": int(r["seed"])}
        item.update({p: _native(r[p]) for p in params})
        item["aes_collision"] = bool(collided.iloc[k])
        item["aes_impact_speed_mps"] = float(speed.iloc[k])
        item["aes_min_distance_m"] = None if not math.isfinite(dist.iloc[k]) else float(dist.iloc[k])
        if "aeb.collision" in ok.columns:
            item["aeb_collision"] = bool(_truthy(ok["aeb.collision"]).iloc[k])
        base = r["scenario_file"] if isinstance(r.get("scenario_file"), str) else scenario
        if base is not None:
            # A variation file's point: its base scenario with its OpenSCENARIO parameters.
            sets = [
                f"--param {shlex.quote(f'{p[len(OSC_PREFIX):]}={osc_value_text(_native(r[p]))}')}"
                for p in params
                if p.startswith(OSC_PREFIX) and _present(r[p])
            ]
            sets += [f"--set {p}={_native(r[p])}" for p in params if not p.startswith(OSC_PREFIX)]
            if "sensor.seed" not in params:
                sets.append(f"--set sensor.seed={int(r['seed'])}")
            item["command"] = " ".join(["aes simulate", shlex.quote(base), *sets])
        rows.append(item)
    return rows


def _present(value: Any) -> bool:
    return value is not None and value == value  # not None, not NaN


def format_summary(summary: Mapping[str, Any]) -> str:
    """The one-screen text of :func:`sweep_summary`."""
    pct = lambda x: "-" if x is None else f"{100 * x:.1f} %"  # noqa: E731
    lines = [
        f"runs {summary['runs']}  errors {summary['errors']}  threats {summary['threats']}  "
        f"(parameters: {', '.join(summary['parameters']) or 'none'})"
    ]
    conf = int(round(100 * summary["confidence"]))
    for system, label in (("aes", "AES system"), ("aeb", "AEB only")):
        a = summary["avoidance"].get(system)
        if a and a["runs"]:
            lo, hi = a["interval"]
            lines.append(
                f"avoidance {label:<10} {a['count']:>6}/{a['runs']:<6} {pct(a['rate']):>8}  "
                f"[{pct(lo)}, {pct(hi)}] ({conf} % Wilson)"
            )
    red = summary.get("impact_speed_reduction_mps")
    if red and red.get("runs"):
        lines.append(
            f"impact speed reduction AEB->AES over {red['runs']} runs with a collision: mean {red['mean']:.2f} m/s, "
            f"p05 {red['p05']:.2f}, median {red['median']:.2f}, p95 {red['p95']:.2f}, min {red['min']:.2f}, "
            f"max {red['max']:.2f}"
        )
    for system, counts in summary["interventions"].items():
        if counts:
            lines.append(f"interventions {system}: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    f = summary.get("false_interventions")
    if f:
        lo, hi = f["interval"]
        lines.append(
            f"false interventions (AES on non-threat runs) {f['count']}/{f['runs']} {pct(f['rate'])} "
            f"[{pct(lo)}, {pct(hi)}]"
        )
    if summary["worst"]:
        lines.append("worst runs:")
        for w in summary["worst"]:
            outcome = (
                f"collision at {w['aes_impact_speed_mps']:.2f} m/s" if w["aes_collision"]
                else f"closest {w['aes_min_distance_m'] if w['aes_min_distance_m'] is None else round(w['aes_min_distance_m'], 3)} m"
            )
            lines.append(f"  run {w['run']}: {outcome}" + (f"   {w['command']}" if "command" in w else ""))
    return "\n".join(lines)
