"""Names of the library's choices, and warnings: shared by the package's modules."""
from __future__ import annotations

import os
import warnings as _warnings
from typing import Iterable, Sequence

from ._subshade import Error

SCHEMES = ("catmark", "loop")
BOUNDARIES = ("corner", "edge")
AVERAGES = ("linear", "spherical")
FIELDS = ("nL", "nS", "A1", "A2", "A3", "A4")
APPROACHES = ("A1", "A2", "A3", "A4")
SHARP_WEIGHTS = ("theory", "regular", "boundary", "zero")  # ss_sharp_weights order
UV_LINEAR = ("all", "none", "corners-only", "corners-plus1", "corners-plus2", "boundaries")  # ss_fvar_linear
NORMALS_FROM = ("area", "input")  # ss_normals_from
MODES = ("shaded", "isophotes", "reflection", "weights", "angle", "ev")


class SubshadeWarning(UserWarning):
    """A warning of the subshade library (unused vertices, A3's automatic level, ...)."""


def warn_all(lines: Iterable[str], stacklevel: int = 3) -> None:
    """Issue each library warning line through Python's warnings module."""
    for line in lines:
        _warnings.warn(line, SubshadeWarning, stacklevel=stacklevel)


def choice(name: str, value: str, choices: Sequence[str]) -> int:
    """Index of value in choices, or Error naming the option and the choices."""
    if isinstance(value, str) and value in choices:
        return choices.index(value)
    raise Error(f"{name} must be one of {', '.join(choices)} (got {value!r})")


def scheme_index(scheme: str, face_offsets) -> int:
    """0 (Catmull-Clark) or 1 (Loop); "auto" is Loop for an all-triangle mesh, as the command."""
    if scheme == "auto":
        sizes = face_offsets[1:] - face_offsets[:-1]
        return 1 if len(sizes) and bool((sizes == 3).all()) else 0
    return choice("scheme", scheme, SCHEMES)


def field_name(field: str) -> str:
    """The canonical field name; "nl"/"a4" etc. are accepted as the command accepts them."""
    for f in FIELDS:
        if field == f or (isinstance(field, str) and field.lower() == f.lower()):
            return f
    raise Error(f"field must be one of {', '.join(FIELDS)} (got {field!r})")


def whole(name: str, value, lo: int, hi: int) -> int:
    """value as an int in lo..hi, or Error naming the option."""
    if isinstance(value, bool) or not isinstance(value, (int,)) and not hasattr(value, "__index__"):
        raise Error(f"{name} must be a whole number from {lo} to {hi} (got {value!r})")
    v = int(value)
    if not lo <= v <= hi:
        raise Error(f"{name} must be a whole number from {lo} to {hi} (got {v})")
    return v


def half_physical_memory() -> int:
    """The commands' default memory budget: half the physical memory (0 when unknown)."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // 2
    except (ValueError, OSError):
        return 0
