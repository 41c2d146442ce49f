"""aes.obb_intersects / aes.obb_distance against shapely (GEOS) on > 10⁵
box pairs: random, rotated, nested, touching, near-touching at known gaps,
degenerate (segments and points); the documented 1.5 nm tolerance band is
the only place the two may differ, and only towards "intersects". Argument
errors name the array, row and column."""

from __future__ import annotations

import math

import numpy as np
import pytest

import aes

shapely = pytest.importorskip("shapely")

RNG_SEED = 20240611
#: Core tolerance: pairs whose true distance is at most √2·1e-9 m may be
#: reported intersecting (no false negative under rounding).
BAND_M = math.sqrt(2.0) * 1e-9


def corners(boxes: np.ndarray) -> np.ndarray:
    """(N, 4, 2) corners of (cx, cy, heading, length, width) rows."""
    cx, cy, h, length, width = boxes.T
    c, s = np.cos(h), np.sin(h)
    hl, hw = length / 2.0, width / 2.0
    local = np.stack([np.stack([hl, hw], -1), np.stack([-hl, hw], -1), np.stack([-hl, -hw], -1), np.stack([hl, -hw], -1)], 1)
    x = cx[:, None] + c[:, None] * local[..., 0] - s[:, None] * local[..., 1]
    y = cy[:, None] + s[:, None] * local[..., 0] + c[:, None] * local[..., 1]
    return np.stack([x, y], -1)


def geometries(boxes: np.ndarray) -> np.ndarray:
    """shapely geometries of the rows: polygons, or a segment (one size 0) or
    a point (both 0) for degenerate boxes, so GEOS sees a valid geometry."""
    pts = corners(boxes)
    out = np.empty(len(boxes), dtype=object)
    full = (boxes[:, 3] > 0) & (boxes[:, 4] > 0)
    out[full] = shapely.polygons(pts[full])
    for i in np.flatnonzero(~full):
        p = pts[i]
        if boxes[i, 3] > 0 or boxes[i, 4] > 0:
            # Two opposite corners span the segment (corners 0 and 2 coincide
            # with 3 and 1 when the width is 0, with 1 and 3 for length 0).
            out[i] = shapely.LineString([p[0], p[2]])
        else:
            out[i] = shapely.Point(p[0])
    return out


def random_pairs(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    def boxes(k):
        return np.column_stack(
            [rng.uniform(-4, 4, k), rng.uniform(-4, 4, k), rng.uniform(-np.pi, np.pi, k), rng.uniform(0.05, 5, k), rng.uniform(0.05, 3, k)]
        )

    return boxes(n), boxes(n)


def nested_pairs(rng, n):
    a = np.column_stack([rng.uniform(-50, 50, n), rng.uniform(-50, 50, n), rng.uniform(-4, 4, n), rng.uniform(3, 6, n), rng.uniform(2, 4, n)])
    b = a.copy()
    b[:, 2] = rng.uniform(-4, 4, n)
    b[:, 3] = rng.uniform(0.0, 0.5, n)
    b[:, 4] = rng.uniform(0.0, 0.5, n)
    return a, b


def degenerate_pairs(rng, n):
    a, b = random_pairs(rng, n)
    which = rng.integers(0, 3, size=(n, 2))
    for boxes, col in ((a, 0), (b, 1)):
        boxes[which[:, col] == 1, 3] = 0.0
        boxes[which[:, col] == 2, 3:5] = 0.0
    return a, b


def axis_aligned_touching(rng, n):
    """Dyadic sizes and positions: every corner is exact in binary, so the
    boxes touch exactly along an edge or at a corner."""
    q = lambda lo, hi, k: rng.integers(lo, hi, k) / 8.0  # noqa: E731
    a = np.column_stack([q(-80, 80, n), q(-80, 80, n), np.zeros(n), q(1, 40, n), q(1, 24, n)])
    b = np.column_stack([np.zeros(n), np.zeros(n), np.zeros(n), q(1, 40, n), q(1, 24, n)])
    side = rng.integers(0, 4, n)
    dx = (a[:, 3] + b[:, 3]) / 2.0
    dy = (a[:, 4] + b[:, 4]) / 2.0
    # Slide along the shared edge by a dyadic fraction of the overlap range.
    slide_x = q(-8, 9, n) * dx
    slide_y = q(-8, 9, n) * dy
    b[:, 0] = a[:, 0] + np.where(side == 0, dx, np.where(side == 1, -dx, slide_x))
    b[:, 1] = a[:, 1] + np.where(side == 2, dy, np.where(side == 3, -dy, slide_y))
    # A quarter of them touch only at a corner.
    corner = rng.random(n) < 0.25
    b[corner, 0] = a[corner, 0] + dx[corner]
    b[corner, 1] = a[corner, 1] + dy[corner]
    return a, b


def test_obb_intersects_equals_shapely_on_many_pairs():
    rng = np.random.default_rng(RNG_SEED)
    parts = [random_pairs(rng, 80_000), nested_pairs(rng, 10_000), degenerate_pairs(rng, 10_000), axis_aligned_touching(rng, 10_000)]
    a = np.concatenate([p[0] for p in parts])
    b = np.concatenate([p[1] for p in parts])
    assert len(a) >= 100_000
    got = aes.obb_intersects(a, b)
    assert got.dtype == np.bool_ and got.shape == (len(a),)
    ga, gb = geometries(a), geometries(b)
    want = shapely.intersects(ga, gb)
    differ = got != want
    # Never a false negative; a false positive only inside the band.
    assert not np.any(differ & want), np.flatnonzero(differ & want)[:10]
    if np.any(differ):
        gap = shapely.distance(ga[differ], gb[differ])
        assert np.all(gap <= BAND_M * 1.01), gap.max()
    # The categories did what they say: a mix of both answers overall,
    # every nested pair intersects, every exactly touching pair too.
    assert 0.2 < got[:80_000].mean() < 0.8
    assert np.all(got[80_000:90_000])
    assert np.all(got[-10_000:])
    assert np.all(want[-10_000:])


def test_near_touching_pairs_at_known_gaps():
    """Box B is moved off a face of a rotated box A by a known gap: free
    beyond the tolerance band, intersecting at contact."""
    rng = np.random.default_rng(7)
    n = 4000
    a = np.column_stack([rng.uniform(-30, 30, n), rng.uniform(-30, 30, n), rng.uniform(-np.pi, np.pi, n), rng.uniform(1, 5, n), rng.uniform(0.5, 2, n)])
    heading_b = a[:, 2] + rng.choice([0.0, np.pi / 2], n)  # B's face parallel to A's
    b_len, b_wid = rng.uniform(0.3, 2, n), rng.uniform(0.3, 2, n)
    # Along A's width axis: centre distance = half widths + gap.
    b_half_across = np.where(heading_b == a[:, 2], b_wid, b_len) / 2.0
    for gap, expect in ((1e-6, False), (1e-8, False), (0.0, True), (-1e-6, True)):
        dist = a[:, 4] / 2.0 + b_half_across + gap
        normal = np.column_stack([-np.sin(a[:, 2]), np.cos(a[:, 2])])
        b = np.column_stack([a[:, 0] + dist * normal[:, 0], a[:, 1] + dist * normal[:, 1], heading_b, b_len, b_wid])
        got = aes.obb_intersects(a, b)
        assert np.all(got == expect), (gap, np.flatnonzero(got != expect)[:5])
        if gap >= 1e-8:
            # shapely agrees, and the distance is the gap.
            assert not np.any(shapely.intersects(geometries(a), geometries(b)))
            d = aes.obb_distance(a, b)
            np.testing.assert_allclose(d, gap, rtol=0, atol=5e-12)


def test_obb_distance_equals_shapely():
    rng = np.random.default_rng(RNG_SEED + 1)
    a, b = random_pairs(rng, 20_000)
    b[:, :2] *= 3.0  # more separated pairs
    d = aes.obb_distance(a, b)
    want = shapely.distance(geometries(a), geometries(b))
    assert np.all(d >= 0.0)
    np.testing.assert_allclose(d, want, rtol=0, atol=1e-9)
    assert np.mean(d > 0) > 0.5
    # Zero exactly where the boxes intersect.
    np.testing.assert_array_equal(d == 0.0, aes.obb_intersects(a, b))


def test_a_single_row_is_used_against_every_row():
    one = np.array([[0.0, 0.0, 0.3, 4.0, 2.0]])
    rng = np.random.default_rng(3)
    many, _ = random_pairs(rng, 500)
    forward = aes.obb_intersects(one, many)
    backward = aes.obb_intersects(many, one)
    explicit = aes.obb_intersects(np.repeat(one, 500, axis=0), many)
    np.testing.assert_array_equal(forward, explicit)
    np.testing.assert_array_equal(backward, explicit)
    np.testing.assert_array_equal(aes.obb_distance(one, many), aes.obb_distance(many, one))
    # Empty batches and nested lists.
    assert aes.obb_intersects(np.zeros((0, 5)), np.zeros((0, 5))).shape == (0,)
    assert aes.obb_intersects([[0, 0, 0, 1, 1]], [[0.5, 0.5, 1.0, 1, 1]]).tolist() == [True]


def test_the_thread_count_does_not_change_any_answer():
    rng = np.random.default_rng(RNG_SEED + 2)
    a, b = random_pairs(rng, 60_000)
    one = aes.obb_intersects(a, b, threads=1)
    assert 0.2 < one.mean() < 0.8
    for threads in (2, 3, 7, None):
        np.testing.assert_array_equal(aes.obb_intersects(a, b, threads=threads), one)
    d1 = aes.obb_distance(a, b, threads=1)
    d3 = aes.obb_distance(a, b, threads=3)
    assert d1.tobytes() == d3.tobytes()
    # A broadcast single row, split over threads, is still used everywhere.
    np.testing.assert_array_equal(
        aes.obb_intersects(a[:1], b, threads=4), aes.obb_intersects(np.repeat(a[:1], len(b), axis=0), b, threads=1)
    )
    with pytest.raises(ValueError, match="threads"):
        aes.obb_intersects(a, b, threads=0)
    with pytest.raises(TypeError):
        aes.obb_intersects(a, b, threads=1.5)


def test_argument_errors_name_the_array_row_and_column():
    good = np.zeros((3, 5))
    good[:, 3:] = 1.0
    with pytest.raises(ValueError, match="boxes_a") as exc:
        aes.obb_intersects(np.zeros((3, 4)), good)
    assert isinstance(exc.value, aes.InputError) and exc.value.field == "boxes_a"
    with pytest.raises(ValueError, match="boxes_b.*3.*got 2"):
        aes.obb_intersects(good, good[:2])
    with pytest.raises(ValueError, match="boxes_a"):
        aes.obb_distance(np.zeros(5), good)  # one-dimensional
    bad = good.copy()
    bad[2, 0] = np.nan
    with pytest.raises(ValueError, match=r"row 2, column 0 \(cx\)"):
        aes.obb_intersects(bad, good)
    bad = good.copy()
    bad[1, 4] = -0.1
    with pytest.raises(ValueError, match=r"boxes_b: row 1, column 4 \(width\): must be finite and in \[0, 1e4\] m"):
        aes.obb_distance(good, bad)
    bad = good.copy()
    bad[0, 2] = np.inf
    with pytest.raises(ValueError, match=r"row 0, column 2 \(heading\)"):
        aes.obb_intersects(bad, good)
    with pytest.raises(TypeError, match="boxes_a"):
        aes.obb_intersects("boxes", good)
    with pytest.raises(TypeError, match="boxes_b"):
        aes.obb_intersects(good, {"a": 1})
