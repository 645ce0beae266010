"""Lifetime of an opaque library handle (aerial_context*, aerial_tracker*, aerial_video*).

Subclasses set _destroy (the C function that frees the handle) and _label (for messages), and
store the c_void_p in self._handle. close() is idempotent; the handle is also freed when the object
is garbage-collected or leaves a `with` block.
"""

from __future__ import annotations

from typing import Any, Optional, TypeVar

from . import _native as N
from .errors import BusyError, InvalidArgumentError

_H = TypeVar("_H", bound="NativeHandle")


class NativeHandle:
    _destroy: Optional[str] = None
    _label: str = "handle"
    _handle: Any = None

    @property
    def handle(self) -> Any:
        """The native pointer (as a c_void_p); raises once closed."""
        if self._handle is None or not self._handle.value:
            raise InvalidArgumentError("%s: used after close()" % self._label)
        return self._handle

    def close(self) -> None:
        """Destroy the handle. BusyError while a call on it runs on another thread (the handle
        stays usable; close again once that call has returned)."""
        h, self._handle = self._handle, None
        if h is not None and h.value:
            try:
                N.call(self._destroy, h)
            except BusyError:
                self._handle = h
                raise

    def __enter__(self: _H) -> _H:
        return self

    def __exit__(self, *exc: Any) -> bool:
        self.close()
        return False

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass
