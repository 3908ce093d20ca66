"""The cffi ABI-mode binding: the declarations, read from the public C header (scpcore.h, the one declaration of
the ABI), and the one place that finds and opens libscpcore.

Lookup order, fixed and logged on the "scpcore" logger at DEBUG level:
  1. the file named by the SCPCORE_LIBRARY environment variable, if set (and nothing else then);
  2. libscpcore.so inside this package (where pip installs it);
  3. build/libscpcore.so of a source checkout two folders up (a developer's CMake build).
"""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Any, Callable

import cffi
import numpy as np

from ..errors import STATUS_ERRORS, InternalError, InvalidArgumentError, LibraryNotFoundError

__all__ = ["ffi", "lib", "library_path", "check", "checked_array", "pointer"]

_log = logging.getLogger("scpcore")


def header_path() -> Path:
    """The public C header this package reads its declarations from: the one installed beside it (pip puts it in
    include/ of the package), else the source checkout's (python/scpcore two folders below the repository)."""
    package = Path(__file__).resolve().parents[1]  # scpcore/, this file is scpcore/engine/binding.py
    candidates = [package / "include" / "scpcore" / "scpcore.h",
                  package.parent.parent / "cpp" / "include" / "scpcore" / "scpcore.h"]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise LibraryNotFoundError("cannot find the C header scpcore.h; tried, in order: "
                               + "; ".join(str(c) for c in candidates) + ". Reinstall the package with 'pip install .'")


def declarations(header: str, keep_lines: bool = False) -> str:
    """The header's declarations as cffi's cdef reads them: every preprocessor line and the C++-only lines of
    '#ifdef __cplusplus' blocks left out (cffi drops the comments itself). The header keeps to what cffi parses
    (its conventions, at its top: C99 declarations, no macros in prototypes), so nothing else needs translating.
    keep_lines: those lines blanked instead, so that each declaration keeps its line number (the API reference)."""
    kept: list[str] = []
    in_cplusplus_block = False
    for line in header.splitlines():
        directive = line.strip()
        if directive.startswith("#ifdef __cplusplus"):
            in_cplusplus_block = True
        elif in_cplusplus_block:
            in_cplusplus_block = not directive.startswith("#endif")
        elif not directive.startswith("#"):
            kept.append(line)
            continue
        if keep_lines:
            kept.append("")
    return "\n".join(kept)


ffi = cffi.FFI()
ffi.cdef(declarations(header_path().read_text()))

_LIBRARY_NAME = "libscpcore.so"


def _candidates() -> list[Path]:
    explicit = os.environ.get("SCPCORE_LIBRARY")
    if explicit:
        return [Path(explicit)]
    package = Path(__file__).resolve().parents[1]
    return [package / _LIBRARY_NAME, package.parent.parent / "build" / _LIBRARY_NAME]


def _open() -> tuple[object, Path]:
    tried: list[str] = []
    for candidate in _candidates():
        if not candidate.is_file():
            _log.debug("scpcore library: %s does not exist", candidate)
            tried.append(f"{candidate} (not found)")
            continue
        try:
            handle = ffi.dlopen(str(candidate))
        except OSError as error:
            _log.debug("scpcore library: %s failed to load: %s", candidate, error)
            tried.append(f"{candidate} ({error})")
            continue
        _log.debug("scpcore library: loaded %s", candidate)
        return handle, candidate
    raise LibraryNotFoundError(
        "cannot load libscpcore.so; tried, in order: " + "; ".join(tried)
        + ". Install the package with 'pip install .' or set SCPCORE_LIBRARY to the library file."
    )


lib, library_path = _open()


def last_error() -> str:
    return ffi.string(lib.scp_last_error()).decode("utf-8", "replace")


def check(status: int) -> None:
    """Raise the typed exception for a non-zero scp_status, with the C library's message."""
    if status == 0:
        return
    error_type = STATUS_ERRORS.get(int(status), InternalError)
    raise error_type(last_error())


class OwnedHandle:
    """A C object owned by this Python object: freed once, by close() (idempotent), at the end of a with-block
    or when collected; any use after close() is an InvalidArgumentError naming the kind of object. A subclass
    names its kind and hands over the pointer with its free function (_own) once the C call has made it."""

    _kind = "object"
    _handle: Any = ffi.NULL
    _free: Callable[[Any], None] | None = None

    def _own(self, handle: Any, free: Callable[[Any], None]) -> None:
        self._handle, self._free = handle, free

    @property
    def handle(self) -> Any:
        if self._handle == ffi.NULL:
            raise InvalidArgumentError(f"{self._kind}: used after close()")
        return self._handle

    def close(self) -> None:
        if self._handle != ffi.NULL and self._free is not None:
            handle, self._handle = self._handle, ffi.NULL
            self._free(handle)

    def __enter__(self) -> Any:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        self.close()


def checked_array(value: Any, dtype: np.dtype, shape: tuple[int, ...], name: str) -> np.ndarray:
    """An output array the C side may write into: exact dtype, shape, C order, writeable."""
    if not isinstance(value, np.ndarray):
        raise InvalidArgumentError(f"{name}: expected a numpy array, got {type(value).__name__}")
    if value.dtype != dtype:
        raise InvalidArgumentError(f"{name}: expected dtype {np.dtype(dtype).name}, got {value.dtype.name}")
    if value.shape != shape:
        raise InvalidArgumentError(f"{name}: expected shape {shape}, got {value.shape}")
    if not value.flags.c_contiguous or not value.flags.writeable:
        raise InvalidArgumentError(f"{name}: must be C-contiguous and writeable")
    return value


def pointer(array: np.ndarray, ctype: str) -> Any:
    """A C pointer of type ctype into the array's own buffer (no copy)."""
    return ffi.cast(ctype, ffi.from_buffer(array, require_writable=array.flags.writeable))
