"""Built-in oil patterns and loading them by name.

The presets live in ``bowlcore/data/patterns.json``, each with its friction values and the reasoning
for them (the seed paper's Figure 3 values are lost, so every value there is a stated modelling
choice).
"""

from __future__ import annotations

import json
from functools import lru_cache
from importlib import resources
from typing import Any

from ._core import BowlcoreError, Lane, OilPattern

__all__ = ["load", "names", "describe"]


@lru_cache(maxsize=1)
def _library() -> dict[str, Any]:
    text = resources.files("bowlcore").joinpath("data/patterns.json").read_text(encoding="utf-8")
    data: dict[str, Any] = json.loads(text)["patterns"]
    return data


def names() -> list[str]:
    """Names of the built-in patterns."""
    return sorted(_library())


def describe(name: str) -> dict[str, Any]:
    """The data-file entry of a built-in pattern: description, zones, dry μ and reasoning."""
    lib = _library()
    if not isinstance(name, str) or name not in lib:
        raise BowlcoreError(f"invalid pattern = {name!r}: must be one of {', '.join(sorted(lib))}")
    return dict(lib[name])


def load(name: str, lane: Lane | None = None) -> OilPattern:
    """A built-in pattern by name (``"flat"``, ``"short"``, ``"long"``) as an :class:`OilPattern`."""
    entry = describe(name)
    zones = [tuple(z) for z in entry["zones"]]
    return OilPattern.from_zones(zones, dry_mu=float(entry["dry_mu"]), name=name, lane=lane)
