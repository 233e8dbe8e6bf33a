"""Measures luxel.distributed on a LocalCluster of 1 and of 2 worker
processes (one thread each) against a local render on one thread; the
figures of docs/distributed.md.

    python examples/distributed_scaling.py [scene.toml] [spp]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from dask.distributed import Client, LocalCluster

import luxel
import luxel.distributed


def main() -> None:
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "scenes" / "cornell-box.toml"
    spp = int(sys.argv[2]) if len(sys.argv) > 2 else 64
    scene = luxel.load(path)
    args = dict(width=256, height=256, spp=spp)
    start = time.perf_counter()
    local = np.asarray(scene.render(threads=1, progress=False, **args))  # type: ignore[arg-type]
    base = time.perf_counter() - start
    print(f"{path.name}, 256×256, {spp} spp: local, 1 thread: {base:.2f} s")
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
            luxel.distributed.render(client, scene, threads=1, width=8, height=8, spp=1)  # warm the workers
            start = time.perf_counter()
            image = luxel.distributed.render(client, scene, threads=1, **args)  # type: ignore[arg-type]
            took = time.perf_counter() - start
            same = "bit-identical" if np.array_equal(image, local) else "DIFFERENT"
            print(f"  {workers} worker(s): {took:.2f} s, {base / took:.2f}× the local render, {same}")


if __name__ == "__main__":
    main()
