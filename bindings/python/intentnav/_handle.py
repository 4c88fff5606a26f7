"""The lifetime every wrapped C handle shares: close() (idempotent; later calls raise
HandleClosedError), `closed`, use as a context manager, and destruction on garbage
collection."""

from __future__ import annotations

from typing import Any, Optional


class OwnedHandle:
    """Base of Navigator, Follower and BaseController. Subclasses set ``self._h`` and
    implement ``_destroy(h)`` (the C destroy call) and ``_handle()`` (the checked handle)."""

    _h: Optional[int] = None

    def _destroy(self, handle: int) -> None:
        raise NotImplementedError

    def _before_close(self) -> None:
        """Hook run before the handle is destroyed (e.g. closing dependents)."""

    def _handle(self) -> int:
        raise NotImplementedError

    def close(self) -> None:
        """Destroys the handle; later calls raise HandleClosedError. Idempotent."""
        self._before_close()
        h, self._h = getattr(self, "_h", None), None
        if h:
            self._destroy(h)

    @property
    def closed(self) -> bool:
        return self._h is None

    def __enter__(self) -> Any:
        self._handle()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: the library may be gone
            pass
