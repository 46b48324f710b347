"""The exceptions of ``axlelife`` (raised by the native module, see ``src/errors.rs``)."""

from __future__ import annotations

from typing import Any, Optional


class Error(Exception):
    """Any failure of an axlelife call (the CLI's exit code 2)."""


class InputError(Error, ValueError):
    """Bad input: a file, YAML text, dict or argument that does not validate.

    The attributes name the first problem (``file``, ``line``, ``column``, ``field``,
    ``value``, ``message``); ``errors`` lists every problem found (the library reports all
    of them at once), each a dict with the same keys and ``text``, the CLI's message line.
    """

    def __init__(self, message: str, errors: Optional[list[dict[str, Any]]] = None) -> None:
        super().__init__(message)
        self.errors: list[dict[str, Any]] = list(errors or [])
        first = self.errors[0] if self.errors else {}
        self.file: Optional[str] = first.get("file")
        self.line: Optional[int] = first.get("line")
        self.column: Optional[int] = first.get("column")
        self.field: Optional[str] = first.get("field")
        self.value: Optional[str] = first.get("value")
        self.message: str = first.get("message", message)


class FileError(Error, OSError):
    """A file could not be read or written (``path``, ``reason``)."""

    def __init__(self, message: str, path: str = "", reason: str = "") -> None:
        Error.__init__(self, message)
        self.path = path
        self.reason = reason

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class NumericalError(Error):
    """A numerical method failed (no convergence, divergence); the message says where."""


class RuleFailed(Error):
    """An error-severity acceptance rule failed (``check(..., raise_on_fail=True)``).

    ``verdict`` is the :class:`axlelife.Verdict` with every check.
    """

    def __init__(self, message: str, verdict: Any = None) -> None:
        super().__init__(message)
        self.verdict = verdict
