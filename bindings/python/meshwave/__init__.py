"""meshwave: compression of mesh animations.

    import meshwave
    anim = meshwave.read_animation("walk.glb")          # frames x vertices x 3 float32
    data = meshwave.encode(anim, rate=2)                 # .mwv bytes
    back = meshwave.decode(data, original_connectivity=True)
    print(meshwave.kg(anim, back))                       # KG error in %

Errors raise meshwave.Error (BadInputError, NeedsMoreDataError, LimitError) with the
codec's message; bad arguments raise ValueError or TypeError. The codec releases the
GIL while it runs.
"""
from ._meshwave import (  # noqa: F401
    Animation,
    BadInputError,
    Error,
    LimitError,
    NeedsMoreDataError,
    StreamDecoder,
    decode,
    encode,
    info,
    kg,
    read_animation,
    surface_distance,
    write_animation,
)

__all__ = [
    "Animation", "Error", "BadInputError", "NeedsMoreDataError", "LimitError", "StreamDecoder",
    "read_animation", "write_animation", "encode", "decode", "info", "kg", "surface_distance",
]
__version__ = "0.1.0"
