"""spaceflight: simulate and optimise the flight of launch vehicles, re-entry vehicles
and spacecraft.

Public API (imported lazily, nothing runs at import time):

- :func:`load_case` -- read a shipped case by name or a TOML case file by path;
- :func:`run` -- run a validated case and return an immutable :class:`Result`.
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"
__all__ = ["__version__", "load_case", "run"]


def __getattr__(name: str) -> Any:
    if name in ("load_case", "run"):
        from spaceflight import api

        return getattr(api, name)
    raise AttributeError(f"module 'spaceflight' has no attribute {name!r}")
