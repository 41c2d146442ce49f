"""Reports of an ``aes ncap`` run: text tables, CSV/JSON files, grid figures
(speed x impact location, coloured by verdict, AES next to AEB-only) and the
Markdown of ``docs/ncap.md``."""

from __future__ import annotations

import csv
import json
import os
from typing import Any

__all__ = ["grid_axes", "save_grids_png", "text_report", "write_outputs"]

_COLOURS = {"pass": "#2e9d43", "partial": "#f0a030", "fail": "#c8302c"}


def _varying(results: list[dict[str, Any]]) -> list[str]:
    keys: list[str] = []
    for r in results:
        for k in r["parameters"]:
            if k not in keys:
                keys.append(k)
    return [k for k in keys if len({r["parameters"].get(k) for r in results}) > 1]


def grid_axes(results: list[dict[str, Any]]) -> tuple[list[str], list[str], list[str]]:
    """(column values: test speeds, row labels, the row keys) of one scenario."""
    vary = _varying(results)
    col_key = "Ego_speed_kph"
    # Rows: the parameters that vary at a fixed test speed (one paired with
    # the speed, as CCRm's target speed, is not a grid axis; the point's
    # parameters carry it).
    row_keys = []
    for k in vary:
        if k == col_key:
            continue
        per_speed: dict[Any, set[Any]] = {}
        for r in results:
            per_speed.setdefault(r["parameters"].get(col_key), set()).add(r["parameters"].get(k))
        if any(len(v) > 1 for v in per_speed.values()):
            row_keys.append(k)
    row_keys = [k for k in row_keys if k != "RoadNetwork"]  # paired with the lighting
    cols = sorted({r["parameters"].get(col_key, "?") for r in results}, key=_num)

    def key(r: dict[str, Any]) -> tuple[Any, ...]:
        return tuple((_num(str(r["parameters"].get(k))), str(r["parameters"].get(k))) for k in row_keys)

    ordered = sorted(results, key=key)
    rows: list[str] = []
    for r in ordered:
        label = _row_label(r, row_keys)
        if label not in rows:
            rows.append(label)
    return cols, rows, row_keys


def _num(x: str) -> float:
    try:
        return float(x)
    except ValueError:
        return float("inf")


def _row_label(r: dict[str, Any], row_keys: list[str]) -> str:
    return ", ".join(f"{_short(k)} {r['parameters'].get(k)}" for k in row_keys) or "-"


def _short(key: str) -> str:
    return {
        "ImpactLocation": "impact %",
        "Overlap": "overlap %",
        "Target_init_speed_kph": "target km/h",
        "LightingConditions": "light",
        "RoadNetwork": "road",
    }.get(key, key)


def by_scenario(results: list[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    out: dict[str, list[dict[str, Any]]] = {}
    for r in results:
        out.setdefault(r["scenario"], []).append(r)
    return out


def _cell(res: dict[str, Any]) -> str:
    if not res["collision"]:
        return "ok"
    v = res["impact_speed_kph"]
    return "x" if v is None else f"{v:.0f}"


def markdown_grid(results: list[dict[str, Any]], who: str) -> str:
    """A Markdown table: rows = impact location etc., columns = test speed;
    cells ``ok`` (avoided) or the impact speed in km/h, with the verdict."""
    cols, rows, row_keys = grid_axes(results)
    head = "| " + " / ".join(_short(k) for k in row_keys) + " | " + " | ".join(f"{c} km/h" for c in cols) + " |"
    lines = [head, "|---" * (len(cols) + 1) + "|"]
    for row in rows:
        cells = []
        for c in cols:
            hit = [r for r in results if _row_label(r, row_keys) == row and r["parameters"].get("Ego_speed_kph", "?") == c]
            if not hit:
                cells.append(" ")
                continue
            res = hit[0][who]
            mark = {"pass": "✔", "partial": "◐", "fail": "✘"}[res["verdict"]]
            cells.append(f"{mark} {_cell(res)}")
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def save_grids_png(path: str, results: list[dict[str, Any]], title: str = "") -> None:
    """One row of two panels (AES system, AEB only) per scenario."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    groups = by_scenario(results)
    n = max(len(groups), 1)
    heights = []
    for res in groups.values():
        heights.append(max(1.6, 0.32 * len(grid_axes(res)[1]) + 1.0))
    fig, axes = plt.subplots(n, 2, figsize=(12, sum(heights) + 0.6), squeeze=False,
                             gridspec_kw={"height_ratios": heights or [1]})
    for i, (sid, res) in enumerate(groups.items()):
        cols, rows, row_keys = grid_axes(res)
        for j, (who, name) in enumerate((("aes", "AES system"), ("aeb_only", "AEB only"))):
            ax = axes[i][j]
            for r in res:
                x = cols.index(r["parameters"].get("Ego_speed_kph", "?"))
                y = rows.index(_row_label(r, row_keys))
                out = r[who]
                ax.add_patch(Rectangle((x, y), 0.95, 0.9, color=_COLOURS[out["verdict"]]))
                ax.text(x + 0.47, y + 0.45, _cell(out), ha="center", va="center", fontsize=7, color="white")
            ax.set_xlim(0, len(cols))
            ax.set_ylim(0, len(rows))
            ax.set_xticks([k + 0.47 for k in range(len(cols))])
            ax.set_xticklabels(cols, fontsize=7)
            ax.set_yticks([k + 0.45 for k in range(len(rows))])
            ax.set_yticklabels(rows, fontsize=6)
            ax.set_title(f"{sid}: {name}", fontsize=9)
            ax.set_xlabel("test speed, km/h", fontsize=7)
    fig.suptitle(title + "  (green: avoided, orange: speed reduced >= 5 km/h, red: fail; cells: impact speed km/h)",
                 fontsize=9, y=0.998)
    fig.tight_layout(rect=(0, 0, 1, 0.985))
    fig.savefig(path, dpi=72)
    plt.close(fig)


def write_outputs(out_dir: str, document: dict[str, Any]) -> None:
    """results.json, results.csv and grids.png in ``out_dir``."""
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "results.json"), "w", encoding="utf-8") as f:
        json.dump(document, f, indent=1, allow_nan=False)
    fields = ["scenario", "parameters", "steering_test"]
    sub = ["collision", "impact_speed_kph", "speed_reduction_kph", "min_distance_m", "intervention", "verdict"]
    with open(os.path.join(out_dir, "results.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(fields + [f"aes_{k}" for k in sub] + [f"aeb_only_{k}" for k in sub])
        for r in document["results"]:
            params = ";".join(f"{k}={v}" for k, v in r["parameters"].items())
            w.writerow([r["scenario"], params, r["steering_test"]] + [r["aes"][k] for k in sub] + [r["aeb_only"][k] for k in sub])
    if document["results"]:
        save_grids_png(os.path.join(out_dir, "grids.png"), document["results"], f"Euro NCAP {document['protocol']}")


def text_report(document: dict[str, Any]) -> str:
    lines = [f"Euro NCAP {document['protocol']} ({document['range']} range): {len(document['results'])} test points"]
    header = f"{'scenario':<10} {'points':>6}  {'steering':>8}  {'AES pass':>8} {'partial':>7}  {'AEB pass':>8} {'partial':>7}"
    lines += [header, "-" * len(header)]
    for row in document["summary"]:
        lines.append(
            f"{row['scenario']:<10} {row['points']:>6}  {'yes' if row['steering_test'] else 'no':>8}  "
            f"{row['aes_pass']:>8} {row['aes_partial']:>7}  {row['aeb_pass']:>8} {row['aeb_partial']:>7}"
        )
    for sid, res in by_scenario(document["results"]).items():
        lines.append(f"\n{sid}: per point, AES system | AEB only (ok = avoided, else impact speed km/h)")
        for r in res:
            a, b = r["aes"], r["aeb_only"]
            lab = ", ".join(f"{k}={v}" for k, v in r["parameters"].items() if k in ("Ego_speed_kph", "ImpactLocation", "Overlap", "Target_init_speed_kph", "LightingConditions"))
            lines.append(f"  {lab:<70} {a['verdict']:>7} {_cell(a):>4} ({a['intervention']}) | {b['verdict']:>7} {_cell(b):>4} ({b['intervention']})")
    if document["unsupported"]:
        lines.append("\nnot supported by the closed loop:")
        for u in document["unsupported"]:
            lines.append(f"  {u['scenario']:<10} {u['points']:>3} points: {u['reason']}")
    return "\n".join(lines)
