from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

class Error(Exception): ...
class BadInputError(Error): ...
class NeedsMoreDataError(Error): ...
class LimitError(Error): ...

class Animation:
    def __init__(self, positions: npt.ArrayLike, triangles: npt.ArrayLike, fps: float = 30.0) -> None: ...
    @property
    def positions(self) -> npt.NDArray[np.float32]: ...  # (frames, vertices, 3), a view
    @property
    def triangles(self) -> npt.NDArray[np.int32]: ...  # (triangles, 3)
    @property
    def faces(self) -> Optional[npt.NDArray[np.uint32]]: ...  # corners per face, with polygons
    @property
    def fps(self) -> float: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def attributes(self) -> Dict[str, npt.NDArray[np.float32]]: ...  # glTF TEXCOORD_n, COLOR_0: (vertices, components)
    @property
    def texture(self) -> Optional[Tuple[str, bytes]]: ...  # (mime_type, bytes) of the base color texture
    @property
    def parts(self) -> List[Dict[str, Any]]: ...  # name, first_vertex, vertex_count, first_triangle, triangle_count, material
    @property
    def materials(self) -> List[Dict[str, Any]]: ...  # name, base_color, metallic, roughness, emissive, alpha_mode, ...

def read_animation(path: str, fps: float = 0.0, clip: str = "", node: int = -1, mesh: str = "") -> Animation: ...
def write_animation(path: str, animation: Animation) -> None: ...
def encode(
    animation_or_positions: Union[Animation, npt.ArrayLike],
    triangles: Optional[npt.ArrayLike] = None,
    rate: Optional[float] = None,
    quality: Optional[float] = None,
    max_error: Optional[float] = None,
    mode: str = "auto",
    report: Optional[Dict[str, Any]] = None,
    size: Optional[int] = None,
    **settings: Any,
) -> bytes: ...
def decode(
    data: bytes,
    original_connectivity: bool = False,
    lod: int = -1,
    frames: Optional[Tuple[int, int]] = None,
    temporal_level: int = 0,
    max_bytes: int = 0,
    limits: Optional[Dict[str, int]] = None,
    threads: int = 0,
) -> Animation: ...
def info(data: bytes) -> Dict[str, Any]: ...

class StreamDecoder:
    def __init__(
        self,
        original_connectivity: bool = False,
        lod: int = -1,
        temporal_level: int = 0,
        limits: Optional[Dict[str, int]] = None,
        threads: int = 0,
    ) -> None: ...
    def push(self, data: bytes) -> List[Tuple[int, npt.NDArray[np.float32]]]: ...
    def finish(self) -> None: ...
    @property
    def ended(self) -> bool: ...
    @property
    def frames_delivered(self) -> int: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def triangles(self) -> Optional[npt.NDArray[np.int32]]: ...
    @property
    def attributes(self) -> Optional[Dict[str, npt.NDArray[np.float32]]]: ...
    @property
    def faces(self) -> Optional[npt.NDArray[np.uint32]]: ...

def kg(reference: Animation, test: Animation) -> float: ...
def surface_distance(reference: Animation, test: Animation, frame_step: int = 1, threads: int = 0) -> Dict[str, float]: ...
