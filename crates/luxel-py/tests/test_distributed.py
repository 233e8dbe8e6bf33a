"""luxel.distributed on a LocalCluster of two worker processes."""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import numpy as np
import pytest

import luxel
import luxel.distributed

distributed = pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def client() -> Iterator[object]:
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_a_still_split_into_bands_equals_the_local_render(client: object) -> None:
    scene = luxel.load(ROOT / "scenes" / "cornell-box.toml")
    args = dict(width=48, height=40, spp=4, seed=3)
    local = np.asarray(scene.render(progress=False, **args))  # type: ignore[arg-type]
    for bands in (None, 1, 7):
        remote = luxel.distributed.render(client, scene, bands=bands, **args)  # type: ignore[arg-type]
        assert remote.dtype == np.float32 and np.array_equal(remote, local), bands


def test_frames_are_one_task_each_and_equal_local_renders(client: object) -> None:
    scene = luxel.load(ROOT / "scenes" / "shininess.toml")
    values = [{"materials.teal.shininess": s} for s in (2, 16, 64)]
    frames = luxel.distributed.frames(client, scene, values, width=40, height=30, spp=2)
    for v, frame in zip(values, frames):
        s = scene.copy()
        s["materials.teal.shininess"] = v["materials.teal.shininess"]
        assert np.array_equal(np.asarray(frame), np.asarray(s.render(width=40, height=30, spp=2, progress=False)))
    orbit = luxel.distributed.frames(client, scene, luxel.distributed.orbit(scene, 3), width=32, height=24, spp=1)
    assert len(orbit) == 3 and not np.array_equal(np.asarray(orbit[0]), np.asarray(orbit[1]))
    with pytest.raises(luxel.SceneError) as e:
        luxel.distributed.frames(client, scene, [{"materials.teal.shininess": -1}], width=8, height=8)
    assert e.value.key == "materials.teal.shininess"


def test_the_raster_integrator_goes_by_frames(client: object) -> None:
    with pytest.raises(ValueError, match="frames"):
        luxel.distributed.render(client, luxel.Scene(), integrator="raster", width=8, height=8)
