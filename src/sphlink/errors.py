"""User-facing errors.

Every mistake a user can make in a case (XML syntax, unknown element, bad value, missing file...) is
raised as :class:`CaseError`, which carries the file, the line and the element so that the CLI can
print exactly one line ``FILE:LINE: <element>: what is wrong`` and exit with code 2.
"""

from __future__ import annotations


class CaseError(Exception):
    """An error in the user's input, located in a file (and a line and element when known)."""

    def __init__(self, message: str, file: str | None = None, line: int | None = None,
                 element: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.element = element

    def __str__(self) -> str:
        where = self.file or "<input>"
        if self.line is not None:
            where += f":{self.line}"
        if self.element:
            return f"{where}: <{self.element}>: {self.message}"
        return f"{where}: {self.message}"


class SimulationError(RuntimeError):
    """A run that blew up (NaN, density out of range, too many particles lost...).

    The message names the step, the simulated time and the quantity that went wrong.
    """


class DeviceError(RuntimeError):
    """The requested compute device cannot be used (no CUDA driver or GPU, numba-cuda not installed).

    The message says what is missing and how to get it; the CLI prints it as one line and exits with code 2.
    """
