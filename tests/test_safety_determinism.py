"""Determinism across builds: the fixed closed-loop scenario of
``crates/aes-testkit/src/determinism.rs`` (which the ``no_std`` probe
links), mirrored here operation by operation
through the Python bindings (a build in which serde's ``std`` feature is
enabled), hashes every output bit exactly like the ``no_std`` probe
staticlib does; the probe is built with ``cargo`` and linked into its C
driver (``probe/no-std/driver/main.c``) by this test.

The plant and the world use only ``+ - * /`` and comparisons, in the same
order as the Rust source, so Python floats (IEEE binary64, no fused
multiply-add) reproduce them bit for bit and every difference in the hash
comes from the core. Keep this file in sync with ``determinism.rs``.

This is a second implementation of the test kit's plant on purpose: the
Python build is checked against the probe only if Python computes the
inputs itself, through the public bindings, as a user's script would."""

from __future__ import annotations

import math
import os
import shutil
import struct
import subprocess
from pathlib import Path

import pytest

import aes

REPO = Path(__file__).resolve().parent.parent
PROBE = REPO / "probe" / "no-std"

FNV_OFFSET = 0xCBF29CE484222325
FNV_PRIME = 0x100000001B3
MASK = (1 << 64) - 1
DT = 0.01
STEPS = 600
WHEELBASE_M = 2.884
UNDERSTEER_RAD_PER_MPS2 = 0.0036627
ACTUATOR_TAU_S = 0.1
ACTUATOR_RATE_RADPS = 0.7
MASS_KG = 1800.0
YAW_MOMENT_CURVATURE_PER_NM = 0.000002
YAW_LAG_S = 0.15
STATES = ["off", "standby", "monitoring", "warning", "in_regulation", "aborted"]


class Fnv:
    def __init__(self) -> None:
        self.h = FNV_OFFSET

    def u64(self, x: int) -> None:
        for b in struct.pack("<Q", x):
            self.h ^= b
            self.h = (self.h * FNV_PRIME) & MASK

    def f64(self, x: float) -> None:
        self.u64(struct.unpack("<Q", struct.pack("<d", x))[0])


def hash_output(h: Fnv, out: aes.StepOutput) -> None:
    h.u64(STATES.index(out.state))
    h.f64(out.ttc_s)
    h.f64(out.tte_s)
    h.f64(out.steering_angle_rad)
    h.f64(out.yaw_moment_nm)
    for f in out.brake_forces_n:
        h.f64(float(f))
    h.f64(out.lateral_error_m)
    h.f64(out.heading_error_rad)
    if out.manoeuvre_time_s is None:
        h.u64(MASK)
    else:
        h.f64(out.manoeuvre_time_s)


def run_scenario(steps: int) -> tuple[int, int]:
    """(hash, regulating cycles), as `scenario::run` in Rust."""
    # The paper's policy, as `scenario::tuning()` (the default would brake
    # for the standing pedestrian instead of evading it).
    system = aes.Aes(aes.Vehicle.passenger_car(), aes.Tuning(intervention_policy="paper"))
    h = Fnv()
    regulating = 0
    x, y, psi, v, r, ax = 0.0, 0.0, 0.0, 20.0, 0.0, 0.0
    delta = 0.0
    # [x, y, heading, speed, vy]
    walkers = [[45.0, 0.0, 0.0, 0.0, 0.0], [70.0, -6.0, math.pi / 2, 1.0, 1.0]]
    for k in range(steps):
        time_s = k * DT
        u = v if v > 0.1 else 0.1
        ego = aes.EgoState(
            x_m=x,
            y_m=y,
            heading_rad=psi,
            speed_mps=v,
            yaw_rate_radps=r,
            accel_x_mps2=ax,
            accel_y_mps2=u * r,
            lateral_velocity_mps=0.0,
        )
        c = 1.0 - 0.5 * psi * psi
        s = psi
        targets = []
        for wx, wy, wh, ws, _ in walkers:
            dx = wx - x
            dy = wy - y
            targets.append(
                aes.Target(
                    x_m=c * dx + s * dy,
                    y_m=-s * dx + c * dy,
                    heading_rad=wh - psi,
                    speed_mps=ws,
                    length_m=0.5,
                    width_m=0.5,
                    kind="pedestrian",
                )
            )
        drivable = aes.DrivableSpace(left_limit_m=5.25 - y, right_limit_m=-1.75 - y, heading_to_road_rad=psi)
        out = system.step(time_s=time_s, ego=ego, targets=targets, drivable=drivable, driver_steering_angle_rad=delta)
        hash_output(h, out)
        if out.state == "in_regulation":
            regulating += 1

        aes_steers = out.state == "in_regulation" and out.active_mode in ("steering", "combined")
        target = out.steering_angle_rad if aes_steers else 0.0
        rate = min(max((target - delta) / ACTUATOR_TAU_S, -ACTUATOR_RATE_RADPS), ACTUATOR_RATE_RADPS)
        delta = delta + rate * DT
        rho = delta / (WHEELBASE_M + UNDERSTEER_RAD_PER_MPS2 * u * u) + out.yaw_moment_nm * YAW_MOMENT_CURVATURE_PER_NM / (
            1.0 + 0.01 * u * u
        )
        r = r + (u * rho - r) * (DT / YAW_LAG_S)
        fl, fr, rl, rr = (float(f) for f in out.brake_forces_n)
        braking = fl + fr + rl + rr
        ax = -braking / MASS_KG
        psi = psi + r * DT
        x = x + v * DT * (1.0 - 0.5 * psi * psi)
        y = y + v * DT * psi
        v = v + ax * DT
        if v < 0.0:
            v = 0.0
        for w in walkers:
            w[1] = w[1] + w[4] * DT
    return h.h, regulating


@pytest.fixture(scope="module")
def driver(tmp_path_factory: pytest.TempPathFactory) -> Path:
    cargo = shutil.which("cargo")
    cc = os.environ.get("CC") or shutil.which("cc")
    if cargo is None or cc is None or not (PROBE / "Cargo.toml").exists():
        pytest.skip("needs the source tree, cargo and a C compiler")
    base = os.environ.get("CARGO_TARGET_DIR")
    target_dir = Path(base) / "no-std-probe-target" if base else PROBE / "target"
    env = {k: val for k, val in os.environ.items() if k != "CARGO_TARGET_DIR"}
    subprocess.run([cargo, "build", "--release", "--quiet", "--target-dir", str(target_dir)], cwd=PROBE, env=env, check=True)
    exe = tmp_path_factory.mktemp("probe") / "aes-probe-driver"
    subprocess.run([cc, str(PROBE / "driver" / "main.c"), str(target_dir / "release" / "libaes_no_std_probe.a"), "-o", str(exe)], check=True)
    return exe


def run_driver(exe: Path, steps: int) -> tuple[int, int]:
    text = subprocess.run([str(exe), str(steps)], check=True, capture_output=True, text=True).stdout
    fields = dict(line.split(" ", 1) for line in text.splitlines())
    return int(fields["scenario_hash"], 16), int(fields["regulating_cycles"])


def test_the_mirror_regulates_and_replays_bit_for_bit():
    a = run_scenario(STEPS)
    assert a[1] > 100, "the scenario must reach regulation for the check to mean anything"
    assert run_scenario(STEPS) == a
    assert run_scenario(STEPS - 1)[0] != a[0]


@pytest.mark.parametrize("steps", [1, 150, STEPS])
def test_python_build_and_no_std_probe_give_bit_identical_outputs(driver, steps):
    py_hash, py_regulating = run_scenario(steps)
    probe_hash, probe_regulating = run_driver(driver, steps)
    assert probe_regulating == py_regulating
    assert probe_hash == py_hash, f"no_std {probe_hash:016x} vs Python {py_hash:016x} after {steps} steps"
