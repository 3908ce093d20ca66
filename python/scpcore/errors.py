"""Typed exceptions for scpcore: one per C status code, each carrying the C library's message (STATUS_ERRORS maps
the codes), and the Python layers' own: WeightsError (VGG16 weights), LibraryNotFoundError (the library lookup),
ProvenanceError (a resumed run on another setup) and ReplayMismatchError (a replay that differs
from its log)."""

from __future__ import annotations


class ScpError(Exception):
    """Base class of every error raised by scpcore's engine."""

    status_name = "SCP_ERR"

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


class InvalidArgumentError(ScpError, ValueError):
    """A value, shape, dtype, name or index outside what the engine accepts."""

    status_name = "SCP_ERR_INVALID_ARGUMENT"


class ScpIOError(ScpError, OSError):
    """A file that cannot be read or written."""

    status_name = "SCP_ERR_IO"


class ParseError(ScpError, ValueError):
    """Malformed URDF or scene JSON; the message gives file and line or field."""

    status_name = "SCP_ERR_PARSE"


class GLError(ScpError, RuntimeError):
    """No OpenGL context could be started, or a GL call failed; the message says what was tried."""

    status_name = "SCP_ERR_GL"


class StateError(ScpError, ValueError):
    """A world state that is truncated, corrupt or made by another model."""

    status_name = "SCP_ERR_STATE"


class OutOfMemoryError(ScpError, MemoryError):
    status_name = "SCP_ERR_OUT_OF_MEMORY"


class InternalError(ScpError, RuntimeError):
    """A bug in scpcore: please report the message."""

    status_name = "SCP_ERR_INTERNAL"


class WeightsError(ScpIOError):
    """A VGG16 weights file that is missing, unreadable or not in torchvision's layout; names the path."""

    status_name = "SCP_ERR_IO"


class LibraryNotFoundError(ImportError):
    """libscpcore.so could not be located or loaded; the message lists every place tried."""


# Indexed by scp_status value.
STATUS_ERRORS: dict[int, type[ScpError]] = {
    1: InvalidArgumentError,
    2: ScpIOError,
    3: ParseError,
    4: GLError,
    5: StateError,
    6: OutOfMemoryError,
    7: InternalError,
}


class ProvenanceError(InvalidArgumentError):
    """A resumed run whose parameters resolve to another setup (weights, precision, device, renderer, model or
    version) than the one that started it; names the field."""


class ReplayMismatchError(ScpError, AssertionError):
    """A committed reference run that the current code no longer reproduces: names the reference, the experiment
    and what differed (a physics outcome, a distance beyond its bound, or a pinned verdict)."""

    status_name = "SCP_ERR_REPLAY"
