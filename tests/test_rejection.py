"""aes.Target, aes.DrivableSpace, aes.evaluate_paths and aes.select_path
(paper §IV-C/D) on planned path sets: standing and crossing pedestrians,
a blocked side, cost ordering and the cost formulas recomputed here in
NumPy, stage counts, capacities and argument errors.

Independent references: a dense (1 ms) contact check of the inflated body
against the predicted target poses (the exact box test, itself checked
against shapely in test_collision.py); the proximity cost recomputed from
exact distances on the coarse grid; the severity cost against the time
integral of the accelerations of a fine sampling; the CTRA prediction
against a fine numerical integration."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import aes

SPEED = 20.0
LEFT, RIGHT = 5.25, -1.75  # two 3.5 m lanes, the ego centred in the right one


def trapezoid(y, x):
    """∫ y dx by the trapezoidal rule (np.trapezoid is NumPy ≥ 2 only)."""
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def pedestrian(x, y, heading=0.0, speed=0.0):
    return aes.Target(x_m=x, y_m=y, heading_rad=heading, speed_mps=speed, length_m=0.5, width_m=0.5)


def plan(vehicle, tuning, left=LEFT, right=RIGHT):
    paths = aes.plan_paths(vehicle, tuning, speed_mps=SPEED, left_limit_m=left, right_limit_m=right)
    assert paths
    return paths


def space(left=LEFT, right=RIGHT):
    return aes.DrivableSpace(left_limit_m=left, right_limit_m=right, length_m=120.0)


def body_boxes(vehicle, samples, margin_m=0.0):
    """(n, 5) ego body boxes (cx, cy, heading, length, width) at the samples:
    the rectangle from rear to front bumper, centred between them."""
    front, rear = vehicle.cog_to_front_bumper_m, vehicle.cog_to_rear_bumper_m
    offset = 0.5 * (front + rear)
    h = np.asarray(samples.heading)
    n = len(h)
    return np.column_stack(
        [
            samples.x + offset * np.cos(h),
            samples.y + offset * np.sin(h),
            h,
            np.full(n, vehicle.length_m + 2 * margin_m),
            np.full(n, vehicle.width_m + 2 * margin_m),
        ]
    )


def target_boxes(target, times):
    poses = np.array([target.pose_at(float(t)) for t in times])
    n = len(times)
    return np.column_stack([poses, np.full(n, target.length_m), np.full(n, target.width_m)])


def dense_contact(vehicle, tuning, path, targets, dt=1e-3):
    """Any contact of the body (plus the safety margin) with any target at
    1 ms steps."""
    samples = path.sample(dt)
    ego = body_boxes(vehicle, samples, tuning.safety_margin_m)
    return any(aes.obb_intersects(ego, target_boxes(t, samples.t)).any() for t in targets)


# --- Target -----------------------------------------------------------------


def integrate_ctra(t: aes.Target, horizon: float, steps: int = 20_000):
    """RK4 of x' = v cos ψ, y' = v sin ψ, ψ' = ω, v' = a while moving (a
    braking target stops exactly and holds its pose)."""
    stop = t.speed_mps / -t.accel_mps2 if t.accel_mps2 < 0 else math.inf
    h_end = min(horizon, stop)
    h = h_end / steps
    x, y, psi, v = t.x_m, t.y_m, t.heading_rad, t.speed_mps

    def f(psi, v):
        return v * math.cos(psi), v * math.sin(psi), t.yaw_rate_radps, t.accel_mps2

    for _ in range(steps):
        k1 = f(psi, v)
        k2 = f(psi + 0.5 * h * k1[2], v + 0.5 * h * k1[3])
        k3 = f(psi + 0.5 * h * k2[2], v + 0.5 * h * k2[3])
        k4 = f(psi + h * k3[2], v + h * k3[3])
        x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        psi += h * t.yaw_rate_radps
        v += h * t.accel_mps2
    return x, y, psi


@pytest.mark.parametrize(
    ("speed", "yaw_rate", "accel"), [(1.5, 0.0, 0.0), (8.0, -0.3, 1.5), (12.0, 0.05, 2.0), (3.0, 2.0, -2.0), (6.0, 1e-9, -0.5)]
)
def test_target_ctra_prediction_matches_numerical_integration(speed, yaw_rate, accel):
    t = aes.Target(x_m=10.0, y_m=-3.0, heading_rad=1.2, speed_mps=speed, length_m=0.6, width_m=0.6, yaw_rate_radps=yaw_rate, accel_mps2=accel)
    for horizon in (0.05, 0.7, 1.9, 4.0):
        x, y, psi = t.pose_at(horizon)
        xr, yr, psir = integrate_ctra(t, horizon)
        assert math.hypot(x - xr, y - yr) < 1e-8, horizon
        assert abs(psi - psir) < 1e-9
    # Held at the measured pose before the measurement.
    assert t.pose_at(-1.0) == (10.0, -3.0, 1.2) == t.pose_at(0.0)


def test_target_trajectory_interpolates_and_holds():
    traj = np.array([[0.5, 0.0, 0.0, math.radians(170)], [1.5, 2.0, 1.0, math.radians(-170)], [2.0, 2.0, 3.0, math.radians(-170)]])
    t = aes.Target(x_m=0.0, y_m=0.0, heading_rad=0.0, speed_mps=0.0, length_m=1.0, width_m=1.0, kind="static", trajectory=traj)
    assert t.trajectory.shape == (3, 4) and not t.trajectory.flags.writeable
    np.testing.assert_array_equal(t.trajectory, traj)
    x, y, h = t.pose_at(1.0)
    assert (x, y) == pytest.approx((1.0, 0.5), abs=1e-12)
    assert h == pytest.approx(math.pi, abs=1e-12)  # the short way through 180°
    assert t.pose_at(0.0) == tuple(traj[0, 1:])
    assert t.pose_at(9.0) == tuple(traj[2, 1:])
    assert t.replace(trajectory=None).trajectory is None
    assert t.replace(trajectory=None).pose_at(1.0) == (0.0, 0.0, 0.0)


def test_target_is_frozen_validated_and_pickles():
    t = pedestrian(30.0, 0.5, 1.0, 1.2)
    assert (t.x_m, t.y_m, t.heading_rad, t.speed_mps, t.kind) == (30.0, 0.5, 1.0, 1.2, "pedestrian")
    with pytest.raises(AttributeError):
        t.x_m = 1.0  # type: ignore[misc]
    moved = t.replace(x_m=31.0, kind="cyclist")
    assert moved.x_m == 31.0 and moved.kind == "cyclist" and t.x_m == 30.0
    assert pickle.loads(pickle.dumps(t)) == t
    traj = aes.Target(x_m=0, y_m=0, heading_rad=0, speed_mps=0, length_m=1, width_m=1, trajectory=[[0, 0, 0, 0], [1, 1, 0, 0]])
    assert pickle.loads(pickle.dumps(traj)) == traj
    assert repr(t).startswith("Target(x_m=30.0")
    assert aes.Target.MAX_TARGETS == 16

    for kwargs, field in (
        ({"speed_mps": -1.0}, "speed_mps"),
        ({"width_m": -0.1}, "width_m"),
        ({"x_m": math.nan}, "x_m"),
        ({"kind": "static", "speed_mps": 1.0}, "speed_mps"),
        ({"kind": "tree"}, "kind"),
        ({"trajectory": np.zeros((3, 3))}, "trajectory"),
        ({"trajectory": np.zeros((0, 4))}, "trajectory"),
        ({"trajectory": np.zeros((65, 4))}, "trajectory"),
        ({"trajectory": [[0, 0, 0, 0], [0, 1, 0, 0]]}, "trajectory.time_s"),
        ({"trajectory": [[0, 0, 0, 0], [1, math.inf, 0, 0]]}, "trajectory.x_m"),
    ):
        with pytest.raises(aes.InputError) as exc:
            t.replace(**kwargs)
        assert exc.value.field == field, kwargs
    with pytest.raises(TypeError, match="kind"):
        t.replace(kind=3)
    with pytest.raises(TypeError, match="speed_mps"):
        t.replace(speed_mps="fast")
    with pytest.raises(TypeError):
        t.replace(colour="red")
    with pytest.raises(aes.InputError, match="time_s"):
        t.pose_at(math.nan)


# --- DrivableSpace ------------------------------------------------------------


def test_drivable_strips_cover_the_band_and_block_returns_a_new_space():
    d = aes.DrivableSpace(left_limit_m=5.25, right_limit_m=-1.75)
    strips = d.strips
    assert strips[0][0] == -1.75 and strips[-1][1] == 5.25
    assert all(a[1] == b[0] for a, b in zip(strips, strips[1:]))  # contiguous
    assert all(hi - lo == pytest.approx(0.5) for lo, hi, _ in strips)
    assert all(free == [(-aes.DrivableSpace.REAR_EXTENT_M, 80.0)] for _, _, free in strips)
    blocked = d.block(x_min_m=15.0, x_max_m=30.0, y_min_m=1.4, y_max_m=2.0)
    assert d.strips == strips  # frozen: the original is unchanged
    for lo, hi, free in blocked.strips:
        if lo < 2.0 and hi > 1.4:
            assert free == [(-20.0, 15.0), (30.0, 80.0)]
        else:
            assert free == [(-20.0, 80.0)]
    # Boxes: inside, across a limit, in the blocked region.
    assert d.contains_box(x_m=10.0, y_m=0.0, heading_rad=0.0, length_m=4.8, width_m=1.9)
    assert not d.contains_box(x_m=10.0, y_m=-1.0, heading_rad=0.0, length_m=4.8, width_m=1.9)
    assert not blocked.contains_box(x_m=20.0, y_m=0.8, heading_rad=0.0, length_m=4.8, width_m=1.9)
    assert blocked.contains_box(x_m=40.0, y_m=0.8, heading_rad=0.0, length_m=4.8, width_m=1.9)
    # Errors name the Python keywords.
    for kwargs, field in (
        ({"x_min_m": 5.0, "x_max_m": 1.0, "y_min_m": 0.0, "y_max_m": 1.0}, "x_min_m"),
        ({"x_min_m": 0.0, "x_max_m": 1.0, "y_min_m": 2.0, "y_max_m": 1.0}, "y_min_m"),
        ({"x_min_m": 0.0, "x_max_m": math.nan, "y_min_m": 0.0, "y_max_m": 1.0}, "x_max_m"),
    ):
        with pytest.raises(aes.InputError) as exc:
            d.block(**kwargs)
        assert exc.value.field == field
        assert "s_m" not in str(exc.value) and "d_m" not in str(exc.value), str(exc.value)
    with pytest.raises(aes.InputError) as exc:
        d.contains_box(x_m=math.nan, y_m=0.0, heading_rad=0.0, length_m=1.0, width_m=1.0)
    assert exc.value.field == "x_m"
    with pytest.raises(aes.InputError) as exc:
        aes.DrivableSpace(left_limit_m=-2.0, right_limit_m=1.0)
    assert exc.value.field == "right_limit_m"
    with pytest.raises(aes.InputError) as exc:
        aes.DrivableSpace(left_limit_m=3.0, right_limit_m=-3.0, strip_width_m=0.0)
    assert exc.value.field == "strip_width_m"


# --- evaluate_paths / select_path -------------------------------------------


def test_every_planned_path_is_feasible_in_an_empty_scene(vehicle, tuning):
    paths = plan(vehicle, tuning)
    evals = aes.evaluate_paths(vehicle, tuning, paths, [], space())
    assert len(evals) == len(paths)
    for e in evals:
        assert e.feasible and e.reason == "ok"
        assert e.collision_time_s is None and e.target_index is None and e.drivable_exit_time_s is None
        assert e.proximity_cost == 0.0 and e.severity_cost > 0.0
        assert e.cost == e.severity_cost + e.proximity_cost
        assert e.stage_counts.total == 0
    # Without targets the cheapest path is the gentlest one of its side:
    # the severity grows with the lateral reach on each side.
    for side in ("left", "right"):
        sev = [e.severity_cost for p, e in zip(paths, evals) if p.side == side]
        assert sev == sorted(sev) and len(set(sev)) == len(sev)
    chosen = aes.select_path(evals)
    assert chosen == int(np.argmin([e.cost for e in evals]))


def test_severity_is_the_time_l2_norm_of_the_accelerations(vehicle, tuning):
    """C_severity = K_ay·√(∫(v²ρ)² dt / 1 s) + K_ax·√(∫(dv/dt)² dt / 1 s),
    here from a 1 ms sampling of the path (the core uses the 0.1 s coarse
    grid, so agreement is to the discretisation error, a few per cent)."""
    paths = plan(vehicle, tuning)
    evals = aes.evaluate_paths(vehicle, tuning, paths, [], space())
    for p, e in zip(paths, evals):
        s = p.sample(1e-3)
        a_y = s.speed**2 * s.curvature
        lat = trapezoid(a_y**2, s.t)
        lon = trapezoid(s.accel_x**2, s.t)
        want = tuning.cost_weight_lateral_accel * math.sqrt(lat) + tuning.cost_weight_longitudinal_accel * math.sqrt(lon)
        assert e.severity_cost == pytest.approx(want, rel=0.03), p
        # Not the paper's root of a *sum* over the coarse samples, which is
        # √(1 s/Δt) ≈ 3.2 times larger on the 0.1 s grid (and grid dependent).
        c = p.sample(tuning.coarse_dt_s)
        paper = tuning.cost_weight_lateral_accel * math.sqrt(np.sum((c.speed**2 * c.curvature) ** 2))
        assert e.severity_cost == pytest.approx(paper * math.sqrt(tuning.coarse_dt_s), rel=0.05)


def test_standing_pedestrian_narrow_paths_collide_wider_ones_pass(vehicle, tuning):
    paths = plan(vehicle, tuning)
    targets = [pedestrian(30.0, 0.0)]
    evals = aes.evaluate_paths(vehicle, tuning, paths, targets, space())
    left = [(p, e) for p, e in zip(paths, evals) if p.side == "left"]
    right = [(p, e) for p, e in zip(paths, evals) if p.side == "right"]
    # Right: at most 0.7 m of room, the pedestrian on the centre line.
    assert all(e.reason == "collision" and e.target_index == 0 for _, e in right)
    # Left, by increasing reach: a prefix collides, the rest pass.
    verdicts = [e.feasible for _, e in left]
    first_free = verdicts.index(True)
    assert first_free > 0 and all(verdicts[first_free:])
    # First contact when the front bumper reaches the pedestrian: x = 29.75
    # m after ≈ (29.75 − 2.16 − margin)/20 s.
    reach_s = (30.0 - 0.25 - vehicle.cog_to_front_bumper_m - tuning.safety_margin_m) / SPEED
    t = left[0][1].collision_time_s
    assert t is not None and abs(t - reach_s) <= tuning.coarse_dt_s, (t, reach_s)
    # The conservative coarse check never calls free what a dense check hits;
    # and what it calls a collision is a near miss at worst.
    for p, e in zip(paths, evals):
        if e.feasible:
            assert not dense_contact(vehicle, tuning, p, targets)
    assert any(dense_contact(vehicle, tuning, p, targets) for p, e in right)
    chosen = aes.select_path(evals)
    assert chosen is not None and evals[chosen].feasible and paths[chosen].side == "left"
    feasible = [i for i, e in enumerate(evals) if e.feasible]
    assert chosen == min(feasible, key=lambda i: (evals[i].cost, i))
    # Wider feasible left paths pass farther (less proximity cost) and swerve
    # harder (more severity).
    free_left = [e for _, e in left[first_free:]]
    for a, b in zip(free_left, free_left[1:]):
        assert b.proximity_cost < a.proximity_cost
        assert b.severity_cost > a.severity_cost


def test_proximity_cost_is_the_mean_of_exp_minus_distance(vehicle, tuning):
    """C_proximity = K_prox · Σ wₖ exp(−d_k/d_ref) / Σ wₖ over the coarse grid
    (trapezoidal weights), d_k the exact distance between the bare body and
    the nearest target, recomputed here with obb_distance. Over [0, t9]: no
    post-manoeuvre horizon (its samples follow the end lane, which
    ``Path.sample`` does not cover)."""
    tuning = tuning.replace(post_manoeuvre_horizon_s=0.0)
    paths = plan(vehicle, tuning, 5.25, -5.25)
    targets = [pedestrian(30.0, 0.0), aes.Target(x_m=45.0, y_m=-3.5, heading_rad=0.0, speed_mps=3.0, length_m=1.8, width_m=0.6, kind="cyclist")]
    evals = aes.evaluate_paths(vehicle, tuning, paths, targets, space(5.25, -5.25))
    checked = 0
    for p, e in zip(paths, evals):
        if not e.feasible:
            continue
        s = p.sample(tuning.coarse_dt_s)
        ego = body_boxes(vehicle, s)
        d = np.min([aes.obb_distance(ego, target_boxes(t, s.t)) for t in targets], axis=0)
        w = np.empty(len(s.t))
        w[1:-1] = 0.5 * (s.t[2:] - s.t[:-2])
        w[0] = 0.5 * (s.t[1] - s.t[0])
        w[-1] = 0.5 * (s.t[-1] - s.t[-2])
        want = tuning.cost_weight_proximity * np.sum(w * np.exp(-d / tuning.proximity_reference_distance_m)) / np.sum(w)
        assert e.proximity_cost == pytest.approx(want, rel=1e-12, abs=1e-15)
        checked += 1
    assert checked >= 4


def test_crossing_pedestrian_selected_path_is_clear_of_it(vehicle, tuning):
    paths = plan(vehicle, tuning, 5.25, -5.25)
    targets = [pedestrian(35.0, -2.6, math.pi / 2, 1.5)]
    evals = aes.evaluate_paths(vehicle, tuning, paths, targets, space(5.25, -5.25))
    assert any(e.reason == "collision" for e in evals)
    chosen = aes.select_path(evals)
    assert chosen is not None
    assert not dense_contact(vehicle, tuning, paths[chosen], targets)
    # The pedestrian walks to the left: the right paths pass behind it.
    assert evals[chosen].feasible


def test_blocked_left_side_is_rejected_as_drivable(vehicle, tuning):
    paths = plan(vehicle, tuning)
    drivable = space().block(x_min_m=15.0, x_max_m=70.0, y_min_m=1.25, y_max_m=LEFT)
    evals = aes.evaluate_paths(vehicle, tuning, paths, [], drivable)
    half = vehicle.width_m / 2.0
    rejected = 0
    for p, e in zip(paths, evals):
        if p.side == "right":
            assert e.feasible
        elif p.max_lateral_offset_m + half > 1.4:
            assert e.reason == "drivable" and not e.feasible
            assert 0.0 < e.drivable_exit_time_s < p.duration_s
            rejected += 1
        elif p.max_lateral_offset_m + half < 1.1:
            assert e.feasible
    assert rejected >= sum(p.side == "left" for p in paths) // 2
    assert paths[aes.select_path(evals)].side == "right"
    # "drivable" takes precedence over a collision on the same path.
    evals = aes.evaluate_paths(vehicle, tuning, paths, [pedestrian(30.0, 0.0)], drivable)
    both = [e for e in evals if e.reason == "drivable" and e.collision_time_s is not None]
    assert both and all(e.target_index == 0 for e in both)


def test_stage_counts_sum_to_samples_times_targets(vehicle, tuning):
    # Over [0, t9] (the grid of Path.sample): no post-manoeuvre horizon.
    tuning = tuning.replace(post_manoeuvre_horizon_s=0.0)
    paths = plan(vehicle, tuning)
    targets = [pedestrian(30.0, 0.0), aes.Target(x_m=60.0, y_m=4.5, heading_rad=0.0, speed_mps=0.0, length_m=4.5, width_m=1.8, kind="static"), pedestrian(45.0, -4.0, 0.0, 1.0)]
    evals = aes.evaluate_paths(vehicle, tuning, paths, targets, space())
    for p, e in zip(paths, evals):
        c = e.stage_counts
        assert c.total == c.circumscribed_free + c.inscribed_hit + c.sat_free + c.sat_hit
        assert c.to_dict() == {"circumscribed_free": c.circumscribed_free, "inscribed_hit": c.inscribed_hit, "sat_free": c.sat_free, "sat_hit": c.sat_hit}
        samples = len(p.sample(tuning.coarse_dt_s))
        if e.feasible:
            assert c.total == samples * len(targets)
            assert c.inscribed_hit + c.sat_hit == 0
            assert c.circumscribed_free >= 0.8 * c.total  # a sparse scene
        else:
            # The check stops at the first colliding pair.
            assert c.inscribed_hit + c.sat_hit == 1
            assert c.total < samples * len(targets)


def test_select_path_none_when_nothing_is_feasible(vehicle, tuning):
    paths = plan(vehicle, tuning)
    wall = [aes.Target(x_m=30.0, y_m=y, heading_rad=0.0, speed_mps=0.0, length_m=0.6, width_m=0.9, kind="static") for y in np.arange(-1.75, 5.3, 0.8)]
    evals = aes.evaluate_paths(vehicle, tuning, paths, wall, space())
    assert not any(e.feasible for e in evals)
    assert aes.select_path(evals) is None
    assert aes.select_path([]) is None
    assert aes.select_path(iter(evals)) is None


def test_capacities_and_argument_errors(vehicle, tuning):
    paths = plan(vehicle, tuning)
    d = space()
    many = [pedestrian(20.0 + i, 10.0) for i in range(17)]
    aes.evaluate_paths(vehicle, tuning, paths[:1], many[:16], d)
    with pytest.raises(ValueError, match="targets: more than the capacity of 16") as exc:
        aes.evaluate_paths(vehicle, tuning, paths[:1], many, d)
    assert exc.value.field == "targets"
    with pytest.raises(aes.InputError, match="paths") as exc:
        aes.evaluate_paths(vehicle, tuning, paths * 2, [], d)
    with pytest.raises(TypeError, match="targets"):
        aes.evaluate_paths(vehicle, tuning, paths, [1.0], d)
    with pytest.raises(TypeError, match="paths"):
        aes.evaluate_paths(vehicle, tuning, [None], [], d)
    with pytest.raises(TypeError, match="drivable"):
        aes.evaluate_paths(vehicle, tuning, paths, [], None)
    with pytest.raises(TypeError, match="vehicle"):
        aes.evaluate_paths(tuning, tuning, paths, [], d)
    with pytest.raises(TypeError, match="evaluations"):
        aes.select_path([1])
    with pytest.raises(TypeError, match="targets"):
        aes.evaluate_paths(vehicle, tuning, paths, "ped", d)
    # Any iterable works, and the result does not depend on the container.
    a = aes.evaluate_paths(vehicle, tuning, tuple(paths), (t for t in many[:2]), d)
    b = aes.evaluate_paths(vehicle, tuning, paths, many[:2], d)
    assert [e.cost for e in a] == [e.cost for e in b]
