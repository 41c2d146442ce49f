"""Throughput of `aes.sweep` (docs/sweeps.md): runs per second with 1 and 2
workers on each backend, the cost of one run, and the scheduling overhead of
Ray and Dask per task (a task that does nothing), for the projection to a
cluster. Timings are printed, never asserted.

    python benches/sweep_throughput.py [--runs N] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import time

import aes
from aes.sweeps import Uniform


def _noop(x: int) -> int:
    return x


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=48)
    parser.add_argument("--backends", default="local,ray,dask")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    base = aes.Scenario.from_catalog("vru-crossing")
    kwargs = dict(
        grid={"ego.speed_mps": [14.0, 18.0, 22.0, 26.0]},
        random={"targets[0].speed_mps": Uniform(0.7, 1.7)},
        samples=max(1, args.runs // 4),
        seed=1,
        progress=False,
    )
    out: dict[str, object] = {"runs": 4 * kwargs["samples"], "cpus": os.cpu_count(), "scenario": base.name}
    # One run = the no-intervention reference, the AES and the AEB-only car.
    t0 = time.perf_counter()
    aes.sweep(base, workers=1, **{**kwargs, "samples": 2})
    out["seconds_per_run_1_worker_warm"] = (time.perf_counter() - t0) / 8
    for backend in args.backends.split(","):
        for workers in (1, 2):
            if backend == "ray":
                import ray

                ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
                t0 = time.perf_counter()
                aes.sweep(base, backend="ray", workers=workers, **kwargs)
                seconds = time.perf_counter() - t0
                if workers == 1:
                    remote = ray.remote(_noop)
                    t1 = time.perf_counter()
                    ray.get([remote.remote(i) for i in range(500)])
                    out["ray_seconds_per_empty_task"] = (time.perf_counter() - t1) / 500
                ray.shutdown()
            elif backend == "dask":
                import distributed

                with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None) as c:
                    with distributed.Client(c) as client:
                        t0 = time.perf_counter()
                        aes.sweep(base, backend="dask", workers=workers, **kwargs)
                        seconds = time.perf_counter() - t0
                        if workers == 1:
                            t1 = time.perf_counter()
                            client.gather(client.map(_noop, range(500), pure=False))
                            out["dask_seconds_per_empty_task"] = (time.perf_counter() - t1) / 500
            else:
                t0 = time.perf_counter()
                aes.sweep(base, backend="local", workers=workers, **kwargs)
                seconds = time.perf_counter() - t0
            out[f"{backend}_{workers}_runs_per_s"] = out["runs"] / seconds  # type: ignore[operator]
        out[f"{backend}_speedup_1_to_2"] = out[f"{backend}_2_runs_per_s"] / out[f"{backend}_1_runs_per_s"]  # type: ignore[operator]
    if args.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:<34} {v:.4g}" if isinstance(v, float) else f"{k:<34} {v}")


if __name__ == "__main__":
    main()
