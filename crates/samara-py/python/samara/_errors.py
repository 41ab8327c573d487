"""The exceptions samara raises."""

from __future__ import annotations

from typing import Optional

__all__ = ["ValidationError", "SimulationPanic"]


class ValidationError(ValueError):
    """An invalid scenario, override or study: the same message as the command line's.

    Attributes
    ----------
    key : str or None
        The full key path at fault (``"vehicle.moving_mass_fraction"``), where one key is.
    value : str or None
        The offending value as text, for a value out of range.
    allowed : str or None
        The allowed range, for a value out of range.
    """

    def __init__(
        self,
        message: str,
        key: Optional[str] = None,
        value: Optional[str] = None,
        allowed: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.key = key
        self.value = value
        self.allowed = allowed

    def __reduce__(self):  # keeps the attributes across processes (Dask, Ray)
        return (type(self), (str(self), self.key, self.value, self.allowed))


class SimulationPanic(RuntimeError):
    """A bug inside samara's Rust code (a panic), caught before it could abort Python."""
