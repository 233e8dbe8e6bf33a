"""Types of the native module (docstrings: ``help(luxel.Scene.render)``)."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Union[bool, None, Callable[[int, int], Optional[bool]]]
StrPath = Union[str, "PathLike[str]"]

class Image:
    """A rendered image: linear RGB float32, (height, width, 3) in numpy without a copy."""

    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def shape(self) -> Tuple[int, int, int]: ...
    @property
    def spp(self) -> int: ...
    @property
    def __array_interface__(self) -> Dict[str, Any]: ...
    def save(self, path: StrPath) -> None:
        """Writes .png (8-bit sRGB), .exr or .pfm (linear), as `luxel render -o` does."""
    def encode(self, format: str) -> bytes:
        """The bytes of the image as a "png", "exr" or "pfm" file."""
    def to_srgb8(self) -> npt.NDArray[np.uint8]:
        """The 8-bit sRGB pixels a PNG holds, (H, W, 3)."""
    def _repr_png_(self) -> bytes: ...
    @staticmethod
    def from_array(array: npt.ArrayLike, *, exposure: float = 0.0, tonemap: str = "clamp") -> Image:
        """An image of an (H, W, 3) array of linear RGB."""

class Picture:
    """An 8-bit sRGB image (a contact sheet): (H, W, 3) uint8 in numpy without a copy."""

    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def __array_interface__(self) -> Dict[str, Any]: ...
    def save(self, path: StrPath) -> None:
        """Writes a PNG file."""
    def _repr_png_(self) -> bytes: ...

class Plot:
    """A plot of `luxel plot`: SVG in Jupyter, saved as .svg or .png."""

    @property
    def svg(self) -> str: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    def save(self, path: StrPath) -> None: ...
    def _repr_svg_(self) -> str: ...
    def _repr_png_(self) -> bytes: ...

class Scene:
    """A scene; ``Scene()`` is the built-in one. Values by key path: ``scene["materials.teal.shininess"] = 16``."""

    def __init__(self) -> None: ...
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> Scene:
        """A scene from a dict with the scene file's keys."""
    def __getitem__(self, key: str) -> Any: ...
    def __setitem__(self, key: str, value: Any) -> None: ...
    def render(
        self,
        *,
        spp: Optional[int] = None,
        integrator: Optional[str] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        seed: Optional[int] = None,
        threads: Optional[int] = None,
        time: Optional[float] = None,
        progress: Progress = None,
        rows: Optional[Tuple[int, int]] = None,
    ) -> Image:
        """Renders the scene (arguments override [render] for the call; time in seconds)."""
    def components(
        self,
        *,
        spp: Optional[int] = None,
        integrator: Optional[str] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        seed: Optional[int] = None,
        threads: Optional[int] = None,
        progress: Progress = None,
    ) -> Dict[str, npt.NDArray[np.float32]]:
        """The picture and the parts that add up to it, plus normal, depth, albedo."""
    def explain(
        self,
        x: int,
        y: int,
        *,
        width: Optional[int] = None,
        height: Optional[int] = None,
        spp: Optional[int] = None,
        integrator: Optional[str] = None,
    ) -> Dict[str, Any]:
        """Every term of the lighting at pixel (x, y): `luxel explain --json` as a dict."""
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def spp(self) -> int: ...
    @property
    def integrator(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def materials(self) -> List[str]: ...
    @property
    def lights(self) -> List[Tuple[str, str]]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def files_read(self) -> List[str]: ...
    def copy(self) -> Scene: ...

def load(path: StrPath) -> Scene:
    """Reads a scene file (TOML, JSON) or a model file (OBJ, PLY, glTF, GLB)."""

def loads(text: str, format: str = "toml", name: Optional[str] = None) -> Scene:
    """Reads scene text ("toml" or "json"); `name` is the file name messages give."""

def sweep(
    scene: Scene,
    sets: Sequence[Tuple[str, Sequence[str]]],
    *,
    columns: Optional[int] = None,
    spp: Optional[int] = None,
    integrator: Optional[str] = None,
    width: Optional[int] = None,
    height: Optional[int] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Tuple[List[Tuple[str, Image]], Picture]: ...

def contact_sheet(images: Sequence[Tuple[str, Image]], columns: Optional[int] = None) -> Picture:
    """The images in a labelled grid, `columns` to a row."""

def plot_brdf(scene: Scene, material: str) -> Plot:
    """A material's BRDF lobes, as `luxel plot brdf` draws them."""

def plot_light(scene: Scene, light: Union[int, str]) -> Plot:
    """A point or spot light's falloff and cone, as `luxel plot light` draws them."""

def toml_value(value: Any) -> str:
    """A Python value written as a TOML value."""
