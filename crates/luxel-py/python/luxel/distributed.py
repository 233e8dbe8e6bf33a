"""Rendering on a Dask cluster.

A still image is split into bands of rows, each rendered by a task and
stitched on the client; a sequence of frames (a parameter sweep, a camera
orbit) is one task per frame. A :class:`luxel.Scene` pickles with the
bytes of every file it read (models, textures, environment maps), so the
workers need no shared disk; every pixel is a function of the scene and
the seed alone, so the result is bit-identical to one machine's render.

    from dask.distributed import Client
    import luxel, luxel.distributed

    client = Client("tcp://scheduler:8786")        # or Client() for a local cluster
    scene = luxel.load("scenes/cornell-box.toml")
    image = luxel.distributed.render(client, scene, spp=256)
    frames = luxel.distributed.frames(client, scene, [{"camera.fov": f} for f in (30, 40, 50)])

Install with ``pip install ./crates/luxel-py[distributed]``; docs/distributed.md
says what crosses the network and how it scales.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

from . import Image, Scene

__all__ = ["render", "frames", "orbit"]


def _given(**settings: Any) -> Dict[str, Any]:
    """The render arguments given (not None), to pass on to Scene.render."""
    return {k: v for k, v in settings.items() if v is not None}


def _band(scene: Scene, first: int, end: int, settings: Dict[str, Any], threads: Optional[int]) -> np.ndarray:
    """One task: rows first..end of the image, as float32 (end - first, W, 3)."""
    img = scene.render(rows=(first, end), threads=threads, progress=False, **settings)
    return np.array(img, copy=True)


def _frame(scene: Scene, values: Mapping[str, Any], settings: Dict[str, Any], threads: Optional[int]) -> Image:
    """One task: the scene with ``values`` set, rendered."""
    s = scene.copy()
    for key, value in values.items():
        s[key] = value
    return s.render(threads=threads, progress=False, **settings)


def render(
    client: Any,
    scene: Scene,
    *,
    bands: Optional[int] = None,
    threads: Optional[int] = None,
    spp: Optional[int] = None,
    integrator: Optional[str] = None,
    width: Optional[int] = None,
    height: Optional[int] = None,
    seed: Optional[int] = None,
) -> np.ndarray:
    """Renders a still image on the cluster of ``client`` (a
    ``dask.distributed.Client``): ``bands`` bands of rows (default: four per
    worker thread, at most one per row), each a task, stitched into one
    (H, W, 3) float32 array equal, bit for bit, to ``np.asarray(scene.render(...))``
    with the same arguments. ``threads`` is each task's worker threads
    (default: every core of its machine). The raster integrator draws whole
    frames: use :func:`frames`.
    """
    settings = _given(spp=spp, integrator=integrator, width=width, height=height, seed=seed)
    h = height if height is not None else scene.height
    if (integrator or scene.integrator) == "raster":
        raise ValueError("the raster integrator draws whole frames; render it with luxel.distributed.frames")
    if bands is None:
        cores = sum(client.nthreads().values()) or 1
        bands = 4 * cores
    bands = max(1, min(int(bands), h))
    edges = [round(i * h / bands) for i in range(bands + 1)]
    shared = client.scatter(scene, broadcast=True, hash=False)
    futures = [client.submit(_band, shared, a, b, settings, threads, pure=False) for a, b in zip(edges, edges[1:]) if b > a]
    return np.concatenate(client.gather(futures), axis=0)


def frames(
    client: Any,
    scene: Scene,
    values: Sequence[Mapping[str, Any]],
    *,
    threads: Optional[int] = None,
    spp: Optional[int] = None,
    integrator: Optional[str] = None,
    width: Optional[int] = None,
    height: Optional[int] = None,
    seed: Optional[int] = None,
) -> List[Image]:
    """Renders one frame per entry of ``values`` (key path → value, set on
    a copy of ``scene`` as ``scene[key] = value`` does), each a task on the
    cluster; the images come back in order. A bad key raises
    :class:`luxel.SceneError` from the task that met it."""
    settings = _given(spp=spp, integrator=integrator, width=width, height=height, seed=seed)
    shared = client.scatter(scene, broadcast=True, hash=False)
    futures = [client.submit(_frame, shared, dict(v), settings, threads, pure=False) for v in values]
    return list(client.gather(futures))


def orbit(scene: Scene, count: int, *, degrees: float = 360.0) -> List[Dict[str, Any]]:
    """``count`` camera positions on a circle around the camera's look-at
    point (about the +Y axis, at the camera's height and distance), as the
    ``values`` of :func:`frames`: ``frames(client, scene, orbit(scene, 48))``."""
    if count < 1:
        raise ValueError("an orbit needs at least one frame")
    eye = [float(c) for c in scene["camera.position"]]
    try:
        target = [float(c) for c in scene["camera.look_at"]]
    except Exception:
        target = [0.0, 0.0, 0.0]
    dx, dz = eye[0] - target[0], eye[2] - target[2]
    radius, start = math.hypot(dx, dz), math.atan2(dx, dz)
    out = []
    for i in range(count):
        a = start + math.radians(degrees) * i / count
        out.append({"camera.position": [target[0] + radius * math.sin(a), eye[1], target[2] + radius * math.cos(a)]})
    return out
