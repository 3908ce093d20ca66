"""scpcore: Sensory Commutativity Probability of a robot's degrees of freedom, on a deterministic Bullet +
OpenGL engine driven through a C ABI."""

from __future__ import annotations

__version__ = "0.22.0"

from .engine import assets
from .engine.binding import ffi as _ffi_module_ffi
from .engine.binding import lib as _lib
from .engine.binding import library_path
from .engine.model import DofInfo, Model
from .engine.options import SamplerOptions
from .engine.renderer import Renderer
from .engine.world import World
from .errors import (
    GLError,
    InternalError,
    InvalidArgumentError,
    LibraryNotFoundError,
    OutOfMemoryError,
    ParseError,
    ProvenanceError,
    ReplayMismatchError,
    ScpError,
    ScpIOError,
    StateError,
    WeightsError,
)

_library_version = _ffi_module_ffi.string(_lib.scp_version()).decode()
if _library_version != __version__:
    raise ImportError(
        f"scpcore {__version__} found libscpcore {_library_version} at {library_path}; reinstall the package"
    )

__all__ = [
    "assets",
    "Model",
    "World",
    "Renderer",
    "DofInfo",
    "SamplerOptions",
    "ScpError",
    "InvalidArgumentError",
    "ScpIOError",
    "ParseError",
    "GLError",
    "StateError",
    "OutOfMemoryError",
    "InternalError",
    "LibraryNotFoundError",
    "WeightsError",
    "ProvenanceError",
    "ReplayMismatchError",
    "library_path",
    "__version__",
]
