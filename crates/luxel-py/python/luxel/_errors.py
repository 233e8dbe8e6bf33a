"""The exceptions the engine raises."""

from __future__ import annotations

from typing import Optional

__all__ = ["SceneError", "RenderCancelled"]


class SceneError(ValueError):
    """A scene that could not be read or a value that could not be set.

    ``str(error)`` is the command line's message (file, line, column, the
    line itself with the place marked, and help). The attributes say where:

    - ``file``: the file, as it was named (``"<string>"`` for text, ``"<dict>"``
      for a dict);
    - ``line``, ``column``: 1-based, in characters, or ``None``;
    - ``key``: the key path of the value at fault (``"materials.teal.shininess"``),
      or ``None``.
    """

    def __init__(self, message: str, file: str, line: Optional[int] = None, column: Optional[int] = None, key: Optional[str] = None) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        self.key = key

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (type(self), (self.message, self.file, self.line, self.column, self.key))


class RenderCancelled(Exception):
    """A render stopped by its progress callback (which returned ``False``)."""
