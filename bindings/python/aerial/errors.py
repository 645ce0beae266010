"""Exceptions: one class per aerial_status, each carrying the library's aerial_last_error() text.

The classes also derive from the closest Python built-in (ValueError, OSError, LookupError,
MemoryError, NotImplementedError) so that generic handlers work too.
"""

from __future__ import annotations

from typing import Any, Optional

STATUS_NAMES = {
    0: "AERIAL_OK",
    1: "AERIAL_ERROR_INVALID_ARGUMENT",
    2: "AERIAL_ERROR_OUT_OF_DOMAIN",
    3: "AERIAL_ERROR_BUFFER_TOO_SMALL",
    4: "AERIAL_ERROR_IO",
    5: "AERIAL_ERROR_PARSE",
    6: "AERIAL_ERROR_NOT_FOUND",
    7: "AERIAL_ERROR_NO_DATA",
    8: "AERIAL_ERROR_NOT_CONVERGED",
    9: "AERIAL_ERROR_UNSUPPORTED",
    10: "AERIAL_ERROR_OUT_OF_MEMORY",
    11: "AERIAL_ERROR_INTERNAL",
    12: "AERIAL_ERROR_BUSY",
}


class AerialError(Exception):
    """Base of every error raised by the aerial binding.

    Attributes: status (int aerial_status or None), status_name, message (aerial_last_error()
    text, or the binding's own message), function (the C function that failed, if any).
    """

    status: Optional[int] = None

    def __init__(self, message: str, status: Optional[int] = None,
                 function: Optional[str] = None) -> None:
        super().__init__(message)
        if status is not None:
            self.status = status
        self.message = message
        self.function = function

    @property
    def status_name(self) -> Optional[str]:
        return STATUS_NAMES.get(self.status, "AERIAL_STATUS_UNKNOWN") if self.status is not None \
            else None

    def __str__(self) -> str:
        prefix = ""
        if self.function:
            prefix += self.function + ": "
        if self.status is not None:
            prefix += self.status_name + ": "
        return prefix + self.message


class InvalidArgumentError(AerialError, ValueError):
    status = 1


class OutOfDomainError(AerialError, ValueError):
    status = 2


class BufferTooSmallError(AerialError, ValueError):
    status = 3


class AerialIOError(AerialError, OSError):
    status = 4

    def __init__(self, message: str, status: Optional[int] = None,
                 function: Optional[str] = None) -> None:
        # OSError would read (errno, strerror) out of two positional arguments: give it one.
        OSError.__init__(self, message)
        self.message = message
        self.function = function
        if status is not None:
            self.status = status

    def __str__(self) -> str:
        return AerialError.__str__(self)


class ParseError(AerialError, ValueError):
    status = 5


class NotFoundError(AerialError, LookupError):
    status = 6


class NoDataError(AerialError, ValueError):
    status = 7


class NotConvergedError(AerialError):
    """The solver gave up; `result` (when set) holds how far it got."""
    status = 8
    result = None


class UnsupportedError(AerialError):
    status = 9


class OutOfMemoryError(AerialError, MemoryError):
    status = 10


class InternalError(AerialError):
    status = 11


class BusyError(AerialError, RuntimeError):
    """A tracker or video was in use by another thread (or a context was being changed): nothing
    was done. The binding's own handles serialise their calls, so this comes from sharing a raw
    handle."""
    status = 12


class SymbolNotAvailableError(UnsupportedError, NotImplementedError):
    """The loaded libaerial does not export this function (older or partial build)."""
    status = None


class LibraryNotFoundError(AerialError, ImportError):
    """libaerial could not be located or has the wrong ABI version."""
    status = None


class PoorFitWarning(UserWarning):
    """An estimate the library flagged AERIAL_ESTIMATE_POOR_FIT (do not trust T). `result` is the
    EstimateResult; `reasons` its warnings (high residual, few inliers, T at a bound, sun moved).
    Filter it like any warning: warnings.simplefilter("error", aerial.PoorFitWarning)."""

    def __init__(self, message: str, result: Any = None) -> None:
        super().__init__(message)
        self.result = result
        self.reasons = list(result.warnings) if result is not None else []


_BY_STATUS = {cls.status: cls for cls in (
    InvalidArgumentError, OutOfDomainError, BufferTooSmallError, AerialIOError, ParseError,
    NotFoundError, NoDataError, NotConvergedError, UnsupportedError, OutOfMemoryError,
    InternalError, BusyError)}


def from_status(status: int, message: Optional[str],
                function: Optional[str] = None) -> AerialError:
    cls = _BY_STATUS.get(int(status))
    if cls is None:
        e = AerialError(message or "unknown status %d" % status, status=int(status),
                        function=function)
        return e
    return cls(message or "(no message)", status=int(status), function=function)
