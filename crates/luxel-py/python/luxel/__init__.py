"""Luxel: the lighting models of a first graphics course, exact and fast.

Read a scene exactly as the ``luxel`` command does, set its values by key
path, render it into a numpy array, and see each term of the lighting::

    import numpy as np
    import luxel

    scene = luxel.load("scenes/shininess.toml")     # or luxel.Scene(): the built-in scene
    scene["materials.teal.shininess"] = 16          # validated as the file is
    image = scene.render(spp=4, width=320, height=180)
    pixels = np.asarray(image)                      # (180, 320, 3) float32, linear RGB, no copy
    image.save("out.png")                           # as `luxel render -o out.png` writes it
    scene.explain(160, 90)                          # `luxel explain --json` as a dict
    luxel.sweep(scene, {"materials.teal.shininess": [2, 16, 64]}).sheet

Rendering on a Dask cluster: :mod:`luxel.distributed`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any, Callable, List, Mapping, Optional, Sequence, Tuple, Union

from ._errors import RenderCancelled, SceneError
from ._luxel import Image, Picture, Plot, Scene, __version__, contact_sheet, load, loads, plot_brdf, plot_light
from ._luxel import sweep as _sweep
from ._luxel import toml_value as _toml_value

__all__ = [
    "Image",
    "Picture",
    "Plot",
    "RenderCancelled",
    "Scene",
    "SceneError",
    "Sweep",
    "__version__",
    "contact_sheet",
    "load",
    "loads",
    "plot_brdf",
    "plot_light",
    "sweep",
]

Progress = Union[bool, None, Callable[[int, int], Optional[bool]]]


@dataclass(frozen=True)
class Sweep:
    """The renders of a sweep and their contact sheet.

    ``images`` holds ``(label, image)`` pairs, the first key varying fastest
    (labels as the sheet captions them: ``"shininess = 16"``); ``settings``
    the key → value of each render; ``sheet`` the labelled contact sheet,
    which Jupyter shows.
    """

    images: List[Tuple[str, Image]]
    settings: List[dict[str, Any]]
    sheet: Picture

    def _repr_png_(self) -> bytes:
        return self.sheet._repr_png_()


def sweep(
    scene: Scene,
    values: Mapping[str, Sequence[Any]],
    *,
    columns: Optional[int] = None,
    spp: Optional[int] = None,
    integrator: Optional[str] = None,
    width: Optional[int] = None,
    height: Optional[int] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Sweep:
    """Renders ``scene`` once per combination of ``values`` (key path →
    values to try, e.g. ``{"materials.teal.shininess": [2, 16, 64]}``), as
    ``luxel sweep --set`` does: every combination is validated before any
    render, and a bad key or value raises :class:`SceneError` naming it.

    ``columns`` is the sheet's images per row (default: the number of values
    of the first key); the other arguments are :meth:`Scene.render`'s.
    """
    if not values:
        raise ValueError("a sweep needs at least one key with values, e.g. {'materials.teal.shininess': [2, 16, 64]}")
    keys = list(values)
    texts = [(k, [_toml_value(v) for v in values[k]]) for k in keys]
    images, sheet = _sweep(
        scene, texts, columns=columns, spp=spp, integrator=integrator, width=width, height=height, seed=seed, threads=threads, progress=progress
    )
    # The engine's order: the first key varies fastest.
    combos = [dict(zip(keys, reversed(c))) for c in itertools.product(*(list(values[k]) for k in reversed(keys)))]
    return Sweep(images=list(images), settings=combos, sheet=sheet)
