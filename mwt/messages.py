"""Helpers for error messages."""

from __future__ import annotations

from typing import Any


def shown(value: Any) -> str:
    """``repr(value)``, but an integer of more than 15 digits in scientific notation
    (``1e+300``, not 301 digits; Python already prints floats that way)."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**15:
        return f"{value:.3e}"
    return repr(value)
