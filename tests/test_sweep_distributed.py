"""Sweeps on a real local Ray and a real Dask LocalCluster (issue #14): a
40-run sweep gives, bit for bit, the DataFrame of the local backend.

Skipped only when the optional extra is not installed
(`pip install '.[distributed]'`; `.ci/run` installs it)."""

from __future__ import annotations

import pytest

import aes
from aes.sweeps import Choice, Uniform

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


def test_ray_sweep_equals_the_local_sweep(short, local):
    ray = pytest.importorskip("ray", reason="Ray is not installed: pip install '.[distributed]'")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        df = aes.sweep(short, backend="ray", chunk_size=3, **KWARGS)
    finally:
        ray.shutdown()
    pd.testing.assert_frame_equal(df, local)


def test_dask_sweep_equals_the_local_sweep(short, local):
    distributed = pytest.importorskip("distributed", reason="Dask is not installed: pip install '.[distributed]'")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with distributed.Client(cluster):
            df = aes.sweep(short, backend="dask", chunk_size=3, **KWARGS)
    pd.testing.assert_frame_equal(df, local)
