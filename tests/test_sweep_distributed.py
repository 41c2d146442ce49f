"""Sweeps on a real local Ray and a real Dask LocalCluster (issue #14): a
40-run sweep, and a sweep of a small variation file (the test points'
scenarios imported on the driver and shipped; two of them refused), give,
bit for bit, the DataFrames of the local backend.

Skipped only when the optional extra is not installed
(`pip install '.[distributed]'`; `.ci/run` installs it)."""

from __future__ import annotations

import pytest

import aes
from aes.sweeps import Choice, Uniform
from variation_files import write_variation

pd = pytest.importorskip("pandas")

KWARGS = dict(
    grid={"ego.speed_mps": [14.0, 18.0, 22.0, 26.0]},
    random={"targets[0].speed_mps": Uniform(0.7, 1.7), "sensor.position_noise_std_m": Choice([0.0, 0.05])},
    samples=10,
    seed=2026,
    progress=False,
)


@pytest.fixture(scope="module")
def short() -> aes.Scenario:
    return aes.Scenario.from_catalog("vru-crossing").replace({"ego.s_m": -40.0, "duration_s": 2.5})


@pytest.fixture(scope="module")
def local(short) -> pd.DataFrame:
    df = aes.sweep(short, workers=1, **KWARGS)
    assert len(df) == 40 and df["error"].isna().all()
    return df


VARIATION_KWARGS = dict(grid={"road.friction_coefficient": [0.5, 1.0]}, progress=False, chunk_size=1)


@pytest.fixture(scope="module")
def variation(tmp_path_factory):  # type: ignore[no-untyped-def]
    return write_variation(tmp_path_factory.mktemp("variation") / "ccrs_small.xosc")


@pytest.fixture(scope="module")
def variation_local(variation) -> pd.DataFrame:  # type: ignore[no-untyped-def]
    df = aes.sweep(variation, workers=1, **VARIATION_KWARGS)
    assert len(df) == 12 and df["error"].notna().sum() == 4
    return df


def test_ray_sweep_equals_the_local_sweep(short, local, variation, variation_local):
    ray = pytest.importorskip("ray", reason="Ray is not installed: pip install '.[distributed]'")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        df = aes.sweep(short, backend="ray", chunk_size=3, **KWARGS)
        vdf = aes.sweep(variation, backend="ray", **VARIATION_KWARGS)
    finally:
        ray.shutdown()
    pd.testing.assert_frame_equal(df, local)
    pd.testing.assert_frame_equal(vdf, variation_local)


def test_dask_sweep_equals_the_local_sweep(short, local, variation, variation_local):
    distributed = pytest.importorskip("distributed", reason="Dask is not installed: pip install '.[distributed]'")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with distributed.Client(cluster):
            df = aes.sweep(short, backend="dask", chunk_size=3, **KWARGS)
            vdf = aes.sweep(variation, backend="dask", **VARIATION_KWARGS)
    pd.testing.assert_frame_equal(df, local)
    pd.testing.assert_frame_equal(vdf, variation_local)
