"""The ``aes`` command line.

One subcommand per task; each is a function ``_cmd_<name>(args) -> int`` and
a ``_add_<name>_parser(subparsers)`` that declares its options, so later
commands (``aes simulate``, ``aes scenarios``) slot in beside ``aes plan``.

Exit codes: 0 success, 2 bad input (bad option, bad TOML file, refused
argument, unreadable file), 3 a collision with ``aes simulate
--fail-on-collision``, 130 interrupted. Errors print one line, ``aes: error:
...``, to stderr, never a traceback.

JSON documents (``--json``) round every float to :data:`JSON_DIGITS`
significant digits (``3.01``, not ``3.0100000000000002``), except the paths'
``breakpoints`` of ``aes plan``, which stay exact so that a path can be
rebuilt from them; keys are those of the Python API.

One file of about 900 lines, on purpose: it is one block, the command
line. Its five subcommands (``plan``, ``simulate``, ``scenarios``,
``ncap``, ``sweep``) share the parser class, the one-line errors, the exit
codes, the JSON rounding and the progress line, and each is one
``_add_<name>_parser``/``_cmd_<name>`` pair of about 150 lines that reads
top to bottom. The work itself lives in the library (``aes.simulation``,
``aes.sweeps``, ``aes.openscenario``). When a sixth subcommand comes, the
next step is a package with one module per subcommand.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import threading
import time
from collections.abc import Sequence
from typing import Any

import aes

__all__ = ["main", "build_parser"]

#: Exit code for bad input (as argparse uses for bad options).
EXIT_BAD_INPUT = 2
#: Exit code for a bug in aes itself.
EXIT_INTERNAL_ERROR = 1
#: Exit code of ``aes simulate --fail-on-collision`` when the AES run collided.
EXIT_COLLISION = 3
#: Significant digits of the floats in the ``--json`` documents.
JSON_DIGITS = 12
#: A run that takes longer than this (wall clock, s) gets a progress line on
#: stderr (a terminal only, never with ``--json``).
PROGRESS_AFTER_S = 2.0


#: Keys whose values the JSON documents keep exact (see the module docs).
_EXACT_KEYS = frozenset({"breakpoints"})


def _rounded(value: Any, digits: int = JSON_DIGITS) -> Any:
    """``value`` with every float rounded to ``digits`` significant digits
    (dicts, lists and tuples recursively, except under :data:`_EXACT_KEYS`;
    other values unchanged)."""
    if isinstance(value, float):
        return float(f"{value:.{digits}g}") if math.isfinite(value) else value
    if isinstance(value, dict):
        return {k: v if k in _EXACT_KEYS else _rounded(v, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_rounded(v, digits) for v in value]
    return value


def _dumps(document: Any) -> str:
    """One-line JSON with the floats rounded (:data:`JSON_DIGITS`)."""
    return json.dumps(_rounded(document), allow_nan=False)


class _Progress:
    """A progress line on ``stream`` while a long call runs: nothing for
    the first ``after_s`` seconds, then ``aes: <label> ... 5 s`` rewritten
    in place every second, erased at the end. Only when ``stream`` is a
    terminal and ``enabled``."""

    def __init__(self, label: str, *, enabled: bool = True, stream: Any = None, after_s: float = PROGRESS_AFTER_S) -> None:
        self.stream = sys.stderr if stream is None else stream
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(enabled and callable(isatty) and isatty())
        self.label = label
        self.after_s = after_s
        self.shown = False
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def _run(self) -> None:
        start = time.monotonic()
        if self._stop.wait(self.after_s):
            return
        while True:
            elapsed = time.monotonic() - start
            self.stream.write(f"\raes: {self.label} ... {elapsed:.0f} s")
            self.stream.flush()
            self.shown = True
            if self._stop.wait(1.0):
                return

    def __enter__(self) -> _Progress:
        if self.enabled:
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._thread is None:
            return
        self._stop.set()
        self._thread.join()
        if self.shown:
            self.stream.write("\r\033[K")
            self.stream.flush()


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(self.prog, message)


class _UsageError(Exception):
    def __init__(self, prog: str, message: str) -> None:
        super().__init__(f"{prog}: {message}")
        self.prog = prog
        self.message = message


def build_parser() -> argparse.ArgumentParser:
    """The ``aes`` argument parser with every subcommand."""
    parser = _Parser(
        prog="aes",
        description="Autonomous Emergency Steering: capability estimation, evasive path "
        "planning, collision checking and control (SI units, ISO 8855 axes).",
    )
    parser.add_argument("--version", action="version", version=f"aes {aes.__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    _add_plan_parser(subparsers)
    _add_simulate_parser(subparsers)
    _add_scenarios_parser(subparsers)
    _add_ncap_parser(subparsers)
    _add_sweep_parser(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the ``aes`` command line; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        return int(args.func(args))
    except SystemExit as stop:  # --help, --version
        return stop.code if isinstance(stop.code, int) else 0
    except _UsageError as err:
        print(f"{err.prog}: error: {err.message} (see {err.prog} --help)", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_INTERNAL_ERROR
    except (ValueError, TypeError, OSError) as err:
        print(f"aes: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("aes: interrupted", file=sys.stderr)
        return 130
    except BaseException as err:  # noqa: BLE001 - a bug (incl. a Rust panic): one line, not a traceback
        print(f"aes: internal error: {type(err).__name__}: {_one_line(err)}", file=sys.stderr)
        return EXIT_INTERNAL_ERROR


def _silence_stdout() -> None:
    """After a broken pipe: point stdout at /dev/null so that the
    interpreter's final flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _one_line(err: BaseException) -> str:
    text = " ".join(str(err).split())
    if isinstance(err, OSError) and err.filename is not None and err.strerror:
        text = f"{err.filename}: {err.strerror}"
    field = getattr(err, "field", None)
    if isinstance(field, str) and field in _OPTION_OF_FIELD and text.startswith(field):
        # Name the command-line option the user typed, not the Python keyword.
        text = _OPTION_OF_FIELD[field] + text[len(field) :]
    return text or type(err).__name__


#: Python keyword → command-line option, for error messages.
_OPTION_OF_FIELD = {
    name: "--" + name.replace("_", "-")
    for name in (
        "speed_mps",
        "yaw_rate_radps",
        "heading_rad",
        "road_curvature_per_m",
        "left_limit_m",
        "right_limit_m",
        "scenario",
    )
}


# ---------------------------------------------------------------- aes plan


def _add_plan_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "plan",
        help="plan the evasive path set for one ego state and drivable space",
        description="Plan the evasive path set (paper §IV-B): ten breakpoints per path, "
        "left paths then right paths, within the drivable limits.",
    )
    state = p.add_argument_group("ego state and road")
    state.add_argument("--speed-mps", type=float, default=20.0, help="ego speed, m/s (default 20)")
    state.add_argument(
        "--yaw-rate-radps", type=float, default=0.0, help="ego yaw rate, rad/s (default 0)"
    )
    state.add_argument(
        "--heading-rad",
        type=float,
        default=0.0,
        help="ego heading relative to the road, rad, positive left (default 0)",
    )
    state.add_argument(
        "--road-curvature-per-m",
        type=float,
        default=0.0,
        help="road curvature, 1/m, positive left (default 0)",
    )
    state.add_argument(
        "--left-limit-m",
        type=float,
        default=3.5,
        help="left edge of the drivable space, lateral offset from the ego, m (default 3.5)",
    )
    state.add_argument(
        "--right-limit-m",
        type=float,
        default=-1.5,
        help="right edge of the drivable space, lateral offset from the ego, m (default -1.5)",
    )
    state.add_argument(
        "--scenario",
        type=int,
        default=4,
        help="capability scenario of the paper's Table I, 1..6 (default 4: steering)",
    )
    config = p.add_argument_group("configuration")
    config.add_argument("--vehicle", metavar="FILE.toml", help="vehicle parameters (default: passenger car)")
    config.add_argument("--tuning", metavar="FILE.toml", help="tuning (default: standard)")
    out = p.add_argument_group("output")
    out.add_argument(
        "--plot",
        metavar="FILE.png",
        help="write a top-view PNG of the path set (a directory: DIR/paths.png; no extension: .png added)",
    )
    out.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.set_defaults(func=_cmd_plan)


def _load_config(args: argparse.Namespace) -> tuple[aes.Vehicle, aes.Tuning]:
    vehicle = aes.Vehicle.from_toml(args.vehicle) if args.vehicle else aes.Vehicle.passenger_car()
    tuning = aes.Tuning.from_toml(args.tuning) if args.tuning else aes.Tuning.standard()
    return vehicle, tuning


def _path_summary(path: aes.Path) -> dict[str, Any]:
    bp = path.breakpoints
    curvature = bp[:, 1]  # piecewise linear: its extreme is at a breakpoint
    return {
        "side": path.side,
        "t8_s": float(path.t8_s),
        "duration_s": float(path.duration_s),
        "max_curvature_per_m": float(curvature[abs(curvature).argmax()]),
        "lateral_reach_m": float(path.max_lateral_offset_m),
        "breakpoints": [[float(v) for v in row] for row in bp],
    }


def _cmd_plan(args: argparse.Namespace) -> int:
    vehicle, tuning = _load_config(args)
    inputs = {
        "speed_mps": args.speed_mps,
        "yaw_rate_radps": args.yaw_rate_radps,
        "heading_rad": args.heading_rad,
        "road_curvature_per_m": args.road_curvature_per_m,
        "left_limit_m": args.left_limit_m,
        "right_limit_m": args.right_limit_m,
        "scenario": args.scenario,
    }
    plot = _resolve_plot(args, "aes plan", "paths")
    paths = aes.plan_paths(vehicle, tuning, **inputs)
    summaries = [_path_summary(p) for p in paths]
    reason = None if paths else _no_path_reason(vehicle, tuning, inputs)

    if plot:
        from aes.plot import save_path_set_png

        save_path_set_png(
            plot,
            paths,
            vehicle,
            left_limit_m=args.left_limit_m,
            right_limit_m=args.right_limit_m,
            road_curvature_per_m=args.road_curvature_per_m,
            title=(
                f"aes plan: v = {args.speed_mps:g} m/s, scenario {args.scenario}, "
                f"limits {args.right_limit_m:g} / {args.left_limit_m:g} m"
            ),
        )

    if args.json:
        document = {"input": inputs, "paths": summaries, "plot": plot, "no_path_reason": reason}
        print(_dumps(document))
    else:
        _print_plan_table(inputs, summaries, plot, reason)
    return 0


def _no_path_reason(vehicle: aes.Vehicle, tuning: aes.Tuning, inputs: dict[str, Any]) -> str:
    """Why the planner returned no path, from what it reports: the speed
    against ``tuning.min_speed_mps`` (at the start and after the scenario's
    pre-braking, ``capabilities``), the room between the limits and the body
    plus margin, and the road curvature against the car's capability."""
    v0 = float(inputs["speed_mps"])
    v_min = float(tuning.min_speed_mps)
    if v0 < v_min:
        return f"speed too low: {v0:g} m/s is below tuning.min_speed_mps = {v_min:g} m/s"
    caps = aes.capabilities(vehicle, tuning, speed_mps=v0)
    cap = next(c for c in caps.scenarios if c.number == inputs["scenario"])
    if cap.speed_mps < v_min:
        return (
            f"speed too low: the pre-braking of scenario {inputs['scenario']} leaves "
            f"{cap.speed_mps:.3g} m/s, below tuning.min_speed_mps = {v_min:g} m/s"
        )
    need = 0.5 * float(vehicle.width_m) + float(tuning.lateral_margin_m)
    left, right = float(inputs["left_limit_m"]), float(inputs["right_limit_m"])
    if left < need and -right < need:
        return (
            f"no room: both limits ({right:g} / {left:g} m) are closer than half the body width "
            f"plus tuning.lateral_margin_m ({need:.3g} m)"
        )
    road = abs(float(inputs["road_curvature_per_m"]))
    if road >= float(cap.max_curvature_per_m):
        return (
            f"road too curved: |--road-curvature-per-m| = {road:g} 1/m is beyond the car's maximum "
            f"curvature {cap.max_curvature_per_m:.3g} 1/m at this speed (scenario {inputs['scenario']})"
        )
    if road * cap.speed_mps * 2.0 > 0.5 * math.pi:
        return (
            f"road too curved: at {cap.speed_mps:.3g} m/s a road of curvature {road:g} 1/m turns by more "
            "than pi/2 within 2 s, and the planner does not plan profiles along which it does"
        )
    return (
        "no path fits: every candidate leaves the drivable space (body plus "
        f"tuning.lateral_margin_m = {tuning.lateral_margin_m:g} m) or its profile is not plannable "
        "(longer than 30 s, or the road turns by more than pi/2 along it)"
    )


def _print_plan_table(
    inputs: dict[str, Any], summaries: list[dict[str, Any]], plot: str | None, reason: str | None = None
) -> None:
    print(
        f"speed {inputs['speed_mps']:g} m/s, scenario {inputs['scenario']}, "
        f"drivable space {inputs['right_limit_m']:g} .. {inputs['left_limit_m']:g} m, "
        f"road curvature {inputs['road_curvature_per_m']:g} 1/m"
    )
    header = f"{'#':>3}  {'side':<5}  {'t8 [s]':>7}  {'t9 [s]':>7}  {'max curv. [1/m]':>15}  {'lateral reach [m]':>17}"
    print(header)
    print("-" * len(header))
    for i, s in enumerate(summaries, start=1):
        print(
            f"{i:>3}  {s['side']:<5}  {s['t8_s']:>7.3f}  {s['duration_s']:>7.3f}  "
            f"{s['max_curvature_per_m']:>15.5f}  {s['lateral_reach_m']:>17.3f}"
        )
    left = sum(1 for s in summaries if s["side"] == "left")
    print(f"{left} left and {len(summaries) - left} right paths", end="")
    print(f"; plot written to {plot}" if plot else "")
    if reason:
        print(f"no path: {reason}")


# ------------------------------------------------- aes simulate, aes scenarios


def _add_simulate_parser(subparsers: Any) -> None:
    from aes.simulation import DEFAULT_SCENARIO, MODES

    p = subparsers.add_parser(
        "simulate",
        help="run a closed-loop scenario with the AES (and the AEB-only baseline)",
        description="Run a scenario in closed loop (paper §V): the AES of the Rust core on a "
        "double-track plant with Magic Formula tyres, actuators and perception, and the same "
        "scenario with AEB only. Prints the key figures and writes the paper's figure set.",
    )
    p.add_argument(
        "scenario",
        nargs="?",
        default=DEFAULT_SCENARIO,
        metavar="NAME|FILE.toml|FILE.xosc",
        help=f"a catalog scenario (see 'aes scenarios'), a scenario file or an ASAM OpenSCENARIO base "
        f"scenario (default {DEFAULT_SCENARIO})",
    )
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="set a parameter of a .xosc scenario (repeatable), e.g. --param Ego_speed_kph=40",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        dest="set_fields",
        metavar="PATH=VALUE",
        help="set a scenario field (repeatable, Scenario.replace), e.g. --set ego.speed_mps=25 "
        "--set targets[0].speed_mps=1.5 (the commands 'aes sweep' prints for its worst runs)",
    )
    p.add_argument("--mode", choices=MODES, help="override the scenario's control mode")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the summary")
    p.add_argument(
        "--plot",
        metavar="FILE.png",
        help="write the figures to FILE.png (default without --json: <scenario>.png, "
        "or <scenario>-modes.png with --compare-modes; a directory: that name inside it; "
        "no extension: .png added)",
    )
    p.add_argument("--no-plot", action="store_true", help="write no figure")
    p.add_argument(
        "--csv",
        metavar="FILE.csv",
        help="write every channel of the AES run (one row per controller cycle) to FILE.csv",
    )
    p.add_argument(
        "--fail-on-collision",
        action="store_true",
        help=f"exit with status {EXIT_COLLISION} when the AES run collides (any mode with --compare-modes)",
    )
    p.add_argument("--no-baseline", action="store_true", help="skip the AEB-only baseline run")
    p.add_argument(
        "--compare-modes",
        action="store_true",
        help="run the scenario once per control mode (steering, braking, combined) and draw "
        "the X-Y figure of the three (the paper's lane-change experiment)",
    )
    p.set_defaults(func=_cmd_simulate)


def _resolve_plot(args: argparse.Namespace, command: str, name: str) -> str | None:
    """The file the figure goes to, or None: ``--plot`` as given, inside it
    when it is an existing directory (``DIR/<name>.png``), ``.png`` added
    when it has no extension; without ``--plot`` the default ``<name>.png``
    (``aes simulate`` without ``--json``). Refuses ``--plot ""``, ``--plot``
    with ``--no-plot`` and a format matplotlib cannot write."""
    given = getattr(args, "plot", None)
    no_plot = bool(getattr(args, "no_plot", False))
    if given is not None and not str(given).strip():
        raise _UsageError(command, "--plot: expected a file or directory name, got an empty string")
    if given is not None and no_plot:
        raise _UsageError(command, "--plot and --no-plot exclude each other")
    if no_plot:
        return None
    if given is None:
        return None if args.json or command != "aes simulate" else f"{name}.png"
    target = os.fspath(given)
    if os.path.isdir(target):
        return os.path.join(target, f"{name}.png")
    ext = os.path.splitext(target)[1].lower()
    if not ext:
        return target + ".png"
    from matplotlib.backend_bases import FigureCanvasBase

    formats = FigureCanvasBase.get_supported_filetypes()
    if ext[1:] not in formats:
        raise _UsageError(command, f"--plot: cannot write {ext!r} figures (supported: {', '.join(sorted(formats))})")
    return target


def _plot_target(args: argparse.Namespace, name: str) -> str | None:
    return _resolve_plot(args, "aes simulate", name)


def _cmd_simulate(args: argparse.Namespace) -> int:
    from aes.simulation import load_scenario, simulate, simulate_modes

    try:
        if str(args.scenario).lower().endswith(".xosc"):
            scenario = aes.Scenario.from_openscenario(args.scenario, _parse_params(args.param))  # type: ignore[attr-defined]
        elif args.param:
            raise _UsageError("aes simulate", "--param applies to .xosc scenarios only")
        else:
            scenario = load_scenario(args.scenario)
    except aes.InputError as err:
        if getattr(err, "field", None) != "scenario":
            raise
        # The positional argument, not `aes plan --scenario`.
        raise _UsageError("aes simulate", " ".join(str(err).split())) from None
    if args.set_fields:
        scenario = scenario.replace(_parse_fields(args.set_fields, "aes simulate", "--set"))
    if args.compare_modes:
        if args.mode:
            raise _UsageError("aes simulate", "--mode and --compare-modes exclude each other")
        if args.csv is not None:
            raise _UsageError("aes simulate", "--csv writes one run; it does not apply to --compare-modes")
        plot = _plot_target(args, f"{scenario.name}-modes")
        with _Progress(f"running {scenario.name} in three modes", enabled=not args.json):
            results = simulate_modes(scenario, baseline=not args.no_baseline)
        if plot:
            from aes.plot_sim import save_modes_png

            save_modes_png(plot, results)
        modes = {m: r.metrics() for m, r in results.items()}
        if args.json:
            print(_dumps({"scenario": scenario.name, "modes": modes, "plot": plot}))
        else:
            _print_modes_table(scenario.name, modes, plot)
        collided = any(m["collision"] for m in modes.values())
        return EXIT_COLLISION if args.fail_on_collision and collided else 0

    plot = _plot_target(args, scenario.name)
    if args.csv is not None and not str(args.csv).strip():
        raise _UsageError("aes simulate", "--csv: expected a file name, got an empty string")
    with _Progress(f"running {scenario.name}", enabled=not args.json):
        result = simulate(scenario, mode=args.mode, baseline=not args.no_baseline)
    if plot:
        from aes.plot_sim import save_figure_set

        save_figure_set(plot, result)
    if args.csv:
        result.to_csv(args.csv)
    metrics = result.metrics()
    metrics["plot"] = plot
    metrics["csv"] = args.csv
    if args.json:
        print(_dumps(metrics))
    else:
        _print_simulation(metrics)
    return EXIT_COLLISION if args.fail_on_collision and metrics["collision"] else 0


def _parse_params(items: list[str]) -> dict[str, str]:
    params: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise _UsageError("aes simulate", f"--param: expected NAME=VALUE, got {item!r}")
        params[name.strip()] = value.strip()
    return params


def _parse_fields(items: list[str], prog: str, option: str) -> dict[str, Any]:
    from aes.sweeps import _value

    fields: dict[str, Any] = {}
    for item in items:
        path, sep, value = item.partition("=")
        if not sep or not path.strip() or not value.strip():
            raise _UsageError(prog, f"{option}: expected PATH=VALUE, got {item!r}")
        fields[path.strip()] = _value(value)
    return fields


def _fmt(value: float | None, unit: str, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}f} {unit}"


def _print_simulation(m: dict[str, Any]) -> None:
    rows: list[tuple[str, str]] = [("scenario", f"{m['scenario']} (mode {m['mode']})")]
    if m["activated"]:
        aes_line = (
            f"activated at {m['activation_time_s']:.2f} s (TTC {_fmt(m['trigger_ttc_s'], 's')}, "
            f"TTE {_fmt(m['trigger_tte_s'], 's')}), evades {m['evasion_side']}, {m['replans']} replan(s)"
        )
    else:
        aes_line = "never activated"
    rows.append(("AES", aes_line))
    if m["collision"]:
        outcome = f"COLLISION with {m['collision_with']} at {_fmt(m['impact_speed_mps'], 'm/s', 2)}"
    else:
        outcome = f"no collision, closest {_fmt(m['min_distance_m'], 'm')}"
        if m["pass_side"]:
            outcome += f", passes {m['pass_side']} of the {m['closest_target']}"
    rows.append(("outcome", outcome))
    if m["activated"]:
        rows.append(
            (
                "path tracking",
                f"max |y_e| {_fmt(m['max_lateral_error_m'], 'm')}, max |psi_e| {_fmt(m['max_heading_error_rad'], 'rad')}",
            )
        )
        rows.append(
            (
                "lateral offset",
                f"{_fmt(m['lateral_offset_at_1s_m'], 'm')} / {_fmt(m['lateral_offset_at_2s_m'], 'm')} / "
                f"{_fmt(m['lateral_offset_at_3s_m'], 'm')} at 1 / 2 / 3 s after activation",
            )
        )
    rows.append(
        (
            "dynamics",
            f"max a_y {m['max_lateral_accel_mps2']:.2f} m/s^2, max deceleration "
            f"{m['max_deceleration_mps2']:.2f} m/s^2, road departure {m['max_road_departure_m']:.3f} m",
        )
    )
    if m["aes_unavailable_reason"] is not None:
        rows.append(
            (
                "AES UNAVAILABLE",
                f"{m['aes_unavailable_cycles']} cycle(s), first at {_fmt(m['aes_unavailable_first_s'], 's', 2)}: "
                f"{m['aes_unavailable_reason']}",
            )
        )
    if m.get("dropped_targets_max"):
        rows.append(
            (
                "sensing",
                f"up to {m['dropped_targets_max']} sensed object(s) a cycle did not fit the AES's "
                f"{aes.Target.MAX_TARGETS} targets and were dropped ({m['dropped_target_cycles']} cycle(s))",
            )
        )
    if m["aeb_baseline_collision"] is not None:
        aeb = (
            f"COLLISION at {_fmt(m['aeb_baseline_impact_speed_mps'], 'm/s', 2)}"
            if m["aeb_baseline_collision"]
            else f"no collision, closest {_fmt(m['aeb_baseline_min_distance_m'], 'm')}"
        )
        rows.append(("AEB baseline", aeb))
    if m["plot"]:
        rows.append(("figures", m["plot"]))
    if m.get("csv"):
        rows.append(("channels", m["csv"]))
    width = max(len(k) for k, _ in rows)
    for key, value in rows:
        print(f"{key:<{width}}  {value}")


def _print_modes_table(name: str, modes: dict[str, dict[str, Any]], plot: str | None) -> None:
    print(f"{name}: lateral displacement of the CoG after the activation, per control mode")
    header = f"{'mode':<9}  {'1 s [m]':>8}  {'2 s [m]':>8}  {'3 s [m]':>8}  {'collision':>9}  {'closest [m]':>11}"
    print(header)
    print("-" * len(header))
    for mode, m in modes.items():
        cells = [_fmt(m[f"lateral_offset_at_{k}s_m"], "", 3).strip() for k in (1, 2, 3)]
        closest = _fmt(m["min_distance_m"], "", 3).strip()
        print(
            f"{mode:<9}  {cells[0]:>8}  {cells[1]:>8}  {cells[2]:>8}  {'yes' if m['collision'] else 'no':>9}  {closest:>11}"
        )
    if plot:
        print(f"figure written to {plot}")


def _add_scenarios_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "scenarios",
        help="list the built-in scenarios",
        description="List the built-in closed-loop scenarios (run one with 'aes simulate NAME').",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a list")
    p.add_argument(
        "--show",
        metavar="NAME",
        help="print the TOML of catalog scenario NAME (a template: aes scenarios --show NAME > my.toml)",
    )
    p.set_defaults(func=_cmd_scenarios)


def _cmd_scenarios(args: argparse.Namespace) -> int:
    from aes.simulation import DEFAULT_SCENARIO, scenarios

    catalog = scenarios()
    if args.show is not None:
        names = [n for n, _ in catalog]
        if args.show not in names:
            raise _UsageError("aes scenarios", f"--show: no catalog scenario {args.show!r} (one of {', '.join(names)})")
        text = aes.Scenario.from_catalog(args.show).toml
        if args.json:
            print(_dumps({"name": args.show, "toml": text}))
        else:
            sys.stdout.write(text if text.endswith("\n") else text + "\n")
        return 0
    if args.json:
        print(_dumps({"default": DEFAULT_SCENARIO, "scenarios": [{"name": n, "description": d} for n, d in catalog]}))
        return 0
    width = max(len(n) for n, _ in catalog)
    for name, description in catalog:
        mark = "*" if name == DEFAULT_SCENARIO else " "
        print(f"{mark} {name:<{width}}  {description}")
    print("(* default of 'aes simulate')")
    return 0


# ---------------------------------------------------------------- aes ncap


def _add_ncap_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "ncap",
        help="run the Euro NCAP test matrix (ASAM OpenSCENARIO) with the AES and the AEB-only baseline",
        description="Run every test point of the Euro NCAP scenarios the closed loop can express (from the "
        "shipped OpenSCENARIO files, MPL-2.0), with the AES system and the AEB-only car, graded by the "
        "protocol's rule (docs/ncap.md). Scenarios it cannot express are listed with the reason.",
    )
    p.add_argument("--protocol", choices=("2026", "2023"), default="2026", help="protocol (default 2026)")
    p.add_argument(
        "--range",
        choices=("standard", "extended"),
        default="standard",
        help="the protocol's standard or extended test range (2026; default standard)",
    )
    p.add_argument("--scenario", nargs="+", metavar="ID", help="only these scenarios (e.g. CPLA CCRs)")
    p.add_argument("--json", action="store_true", help="print one JSON document instead of tables")
    p.add_argument("--out", metavar="DIR", help="write results.json and results.csv (and grids.png) to DIR")
    lane = p.add_mutually_exclusive_group()
    lane.add_argument(
        "--in-lane",
        type=float,
        metavar="TOL_M",
        help="steering tests (CPLA, CBLA, CCRs): the drivable space is the ego's lane widened by TOL_M beyond "
        "each lane line; the lane departure is reported (default 0.3: docs/ncap.md)",
    )
    lane.add_argument(
        "--open-surface",
        action="store_true",
        help="steering tests on the file's whole test surface instead of within the lane (the default before the in-lane rule)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    p.set_defaults(func=_cmd_ncap)


def _progress(i: int, n: int, label: str) -> None:
    width = 28
    filled = width * i // max(n, 1)
    end = "\n" if i >= n else ""
    print(f"\r[{'#' * filled}{'.' * (width - filled)}] {i}/{n} {label[:60]:<60}", end=end, file=sys.stderr, flush=True)


def _cmd_ncap(args: argparse.Namespace) -> int:
    from aes.openscenario import ncap

    try:
        plan = ncap.plan(args.protocol, args.scenario, range_name=args.range)
    except ValueError as err:
        message = str(err)
        if message.startswith(("scenario:", "range:")):
            raise _UsageError("aes ncap", message) from None
        raise
    if args.in_lane is not None and not 0.0 <= args.in_lane <= 3.5:
        raise _UsageError("aes ncap", f"--in-lane: expected a tolerance in [0, 3.5] m, got {args.in_lane:g}")
    tolerance_m = None if args.open_surface else (ncap.DEFAULT_IN_LANE_TOLERANCE_M if args.in_lane is None else args.in_lane)
    results = ncap.run(plan, progress=None if args.no_progress or args.json else _progress, in_lane_tolerance_m=tolerance_m)
    document = {
        "protocol": args.protocol,
        "range": args.range,
        "in_lane_tolerance_m": tolerance_m,
        "results": [r.to_dict() for r in results],
        "summary": ncap.summary(results),
        "unsupported": [
            {"scenario": s.scenario_id, "points": len(s.points), "file": os.path.relpath(s.variation_file, ncap.DATA_DIR), "reason": s.reason}
            for s in plan.unsupported
        ],
    }
    if args.out:
        from aes.openscenario.report import write_outputs

        write_outputs(args.out, document)
    if args.json:
        print(_dumps(document))
        return 0
    from aes.openscenario.report import text_report

    print(text_report(document))
    if args.out:
        print(f"results written to {args.out}")
    return 0




# ---------------------------------------------------------------- aes sweep


def _add_sweep_parser(subparsers: Any) -> None:
    from aes.sweeps import BACKENDS

    p = subparsers.add_parser(
        "sweep",
        help="run a scenario or a Euro NCAP variation file over a grid or random draws of its fields (AES vs AEB-only)",
        description="Run a scenario once per combination of parameters (grid values are a "
        "cartesian product; distributions are drawn per run with a seed derived from --seed and "
        "the run index), each time with the AES and the AEB-only baseline, locally or on Ray or "
        "Dask. SCENARIO may be an OpenSCENARIO variation file (ParameterValueDistribution, e.g. a "
        "Euro NCAP one): every test point is run, with the grid and the draws applied on top, and "
        "its OpenSCENARIO parameters are the osc.<Name> columns. Writes one row per run (Parquet "
        "or CSV) and prints the statistics (docs/sweeps.md).",
    )
    p.add_argument(
        "scenario",
        metavar="NAME|FILE.toml|FILE.xosc",
        help="a catalog scenario, a scenario file, or an OpenSCENARIO file: a variation file (each test point "
        "a base of the sweep) or a base scenario",
    )
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="PATH=SPEC",
        help="a swept field (repeatable): PATH=v1,v2,... | start:stop:step | uniform(lo,hi) | "
        "normal(mean,std) | truncnormal(mean,std,lo,hi) | choice(v1,v2,...), e.g. "
        "--param ego.speed_mps=10:30:5 --param road.friction_coefficient=uniform(0.4,1.2)",
    )
    p.add_argument("--samples", type=int, default=None, metavar="N", help="runs per grid point (default 1)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the sweep (default 0)")
    p.add_argument("--backend", choices=BACKENDS, default="local", help="where the runs execute (default local)")
    p.add_argument("--address", metavar="ADDR", help="Ray or Dask scheduler address (default: a local one)")
    p.add_argument("--workers", type=int, default=None, metavar="N", help="workers (default: the CPU count)")
    p.add_argument(
        "--out",
        metavar="FILE.parquet|FILE.csv",
        help="write one row per run; finished runs go to FILE.journal.jsonl as the sweep goes",
    )
    p.add_argument("--resume", action="store_true", help="complete the sweep recorded in the --out journal")
    p.add_argument("--plot", metavar="DIR", help="write the sweep figures to DIR")
    p.add_argument("--worst", type=int, default=5, metavar="N", help="list the N worst runs (default 5)")
    p.add_argument("--no-reference", action="store_true", help="skip the no-intervention run (no threat column)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the statistics as one JSON object")
    p.set_defaults(func=_cmd_sweep)


def _cmd_sweep(args: argparse.Namespace) -> int:
    from aes.simulation import load_scenario
    from aes.sweeps import Choice, Normal, TruncatedNormal, Uniform, format_summary, parse_spec, sweep, sweep_summary

    prog = "aes sweep"
    grid: dict[str, Any] = {}
    random: dict[str, Any] = {}
    for item in args.param:
        try:
            path, spec = parse_spec(item)
        except ValueError as err:
            raise _UsageError(prog, str(err)) from None
        if path in grid or path in random:
            raise _UsageError(prog, f"--param {path}: given twice")
        if isinstance(spec, (Uniform, Normal, TruncatedNormal, Choice)):
            random[path] = spec
        else:
            grid[path] = spec
    if args.samples is not None and args.samples < 1:
        raise _UsageError(prog, "--samples: must be >= 1")
    if args.out and not str(args.out).lower().endswith((".parquet", ".csv")):
        raise _UsageError(prog, "--out: give a .parquet or .csv file")
    if args.resume and not args.out:
        raise _UsageError(prog, "--resume needs --out (the journal sits next to it)")
    source: Any = args.scenario
    scenario: str = args.scenario  # as the worst runs' `aes simulate` commands take it
    if not str(args.scenario).lower().endswith(".xosc"):
        try:
            source = load_scenario(args.scenario)
        except aes.InputError as err:
            if getattr(err, "field", None) != "scenario":
                raise
            raise _UsageError(prog, " ".join(str(err).split())) from None
        scenario = source.path or source.name
    journal = f"{args.out}.journal.jsonl" if args.out else None
    df = sweep(
        source,
        grid=grid,
        random=random,
        samples=args.samples,
        seed=args.seed,
        backend=args.backend,
        workers=args.workers,
        progress=not args.no_progress,
        address=args.address,
        reference=not args.no_reference,
        journal=journal,
        resume=args.resume,
    )
    if args.out:
        _write_table(df, str(args.out))
        if journal is not None and os.path.exists(journal):
            os.remove(journal)
    plots: list[str] = []
    if args.plot:
        from aes.plot_sweep import save_sweep_plots

        plots = save_sweep_plots(args.plot, df)
    summary = sweep_summary(df, worst=args.worst, scenario=scenario)
    summary["out"] = args.out
    summary["plots"] = plots
    if args.json:
        print(json.dumps(summary, allow_nan=False))
    else:
        print(format_summary(summary))
        if args.out:
            print(f"runs written to {args.out}")
        if plots:
            print(f"figures written to {args.plot} ({len(plots)} files)")
    return 0


def _write_table(df: Any, path: str) -> None:
    """Parquet (pyarrow) or CSV by the extension, written to a temporary
    file and renamed (never a half-written table)."""
    tmp = f"{path}.tmp"
    if path.lower().endswith(".parquet"):
        df.to_parquet(tmp, index=False)
    else:
        df.to_csv(tmp, index=False)
    os.replace(tmp, path)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
