"""A TOML table with its dotted key path, for world-file errors that name the file and the key,
and the patterns the world file's names follow."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

from worlds.spec import Range, WorldError
from worlds.urdf import resolve_urdf

_REF = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")
_MODEL = re.compile(r"^([A-Za-z_]\w*|[A-Za-z_][\w.]*:[A-Za-z_]\w*)$")
_MODULE = re.compile(r"^[A-Za-z_][\w.]*$")
_ENV_ID = r"([A-Za-z_][\w.]*:)?([\w.-]+/)?[\w.-]+-v\d+"
_TASK = re.compile(rf"^({_ENV_ID}|{_REF.pattern[1:-1]})$")
_DEF = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_MISSING = object()


class _Table:
    """A TOML table with its dotted key path, for precise error messages."""

    def __init__(self, source: str, path: str, data: Any):
        self.source, self.path = source, path
        if not isinstance(data, dict):
            self.fail("", f"is a {type(data).__name__}", "a table")
        self.data: dict[str, Any] = data

    def key(self, k: str) -> str:
        return f"{self.path}.{k}" if self.path else k

    def fail(self, k: str, what: str, expected: str) -> None:
        where = self.key(k) if k else (self.path or "<top level>")
        raise WorldError(f"{self.source}: {where}: {what}; expected {expected}")

    def check_keys(self, allowed: tuple[str, ...]) -> None:
        for k in self.data:
            if k not in allowed:
                self.fail(k, "unknown key", "one of " + ", ".join(allowed))

    def raw(self, k: str, default: Any = _MISSING) -> Any:
        if k in self.data:
            return self.data[k]
        if default is _MISSING:
            self.fail(k, "missing", "this key to be set")
        return default

    def number(self, k, default=_MISSING, *, lo=None, hi=None, lo_open=False) -> float:
        v = self.raw(k, default)
        return self._num(k, v, lo, hi, lo_open)

    def _num(self, k, v, lo, hi, lo_open, label="a number") -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.fail(k, f"got {v!r}", label)
        v = float(v)
        if not math.isfinite(v):
            self.fail(k, f"got {v!r}", "a finite number")
        bound = f"{'>' if lo_open else '>='} {lo}" if lo is not None else ""
        if lo is not None and (v <= lo if lo_open else v < lo):
            self.fail(k, f"got {v:g}", f"a number {bound}")
        if hi is not None and v > hi:
            self.fail(k, f"got {v:g}", f"a number <= {hi}")
        return v

    def integer(self, k, default=_MISSING, *, lo=None) -> int:
        v = self.raw(k, default)
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(k, f"got {v!r}", "an integer")
        if lo is not None and v < lo:
            self.fail(k, f"got {v}", f"an integer >= {lo}")
        return v

    def boolean(self, k, default=_MISSING) -> bool:
        v = self.raw(k, default)
        if not isinstance(v, bool):
            self.fail(k, f"got {v!r}", "true or false")
        return v

    def string(self, k, default=_MISSING, *, choices=None, pattern=None, what="a string") -> str:
        v = self.raw(k, default)
        if v is None and default is None:
            return None
        if not isinstance(v, str):
            self.fail(k, f"got {v!r}", what)
        if choices is not None and v not in choices:
            self.fail(k, f"got {v!r}", "one of " + ", ".join(repr(c) for c in choices))
        if pattern is not None and not pattern.match(v):
            self.fail(k, f"got {v!r}", what)
        return v

    def vector(self, k, n, default=_MISSING, *, lo=None, lo_open=False) -> tuple[float, ...]:
        v = self.raw(k, default)
        if not isinstance(v, list) or len(v) != n:
            self.fail(k, f"got {v!r}", f"a list of {n} numbers")
        return tuple(self._num(k, x, lo, None, lo_open, f"a list of {n} numbers") for x in v)

    def range(self, k, default=_MISSING, *, scale=1.0) -> Range | None:
        v = self.raw(k, default)
        if v is None:
            return None
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            x = self._num(k, v, None, None, False) * scale
            return Range(x, x)
        lo, hi = self.vector(k, 2, v)
        if hi < lo:
            self.fail(k, f"got [{lo:g}, {hi:g}]", "[low, high] with low <= high")
        return Range(lo * scale, hi * scale)

    def table(self, k, default=_MISSING) -> _Table | None:
        v = self.raw(k, default)
        return None if v is None else _Table(self.source, self.key(k), v)

    def tables(self, k) -> list[_Table]:
        v = self.raw(k, [])
        if not isinstance(v, list):
            self.fail(k, f"is a {type(v).__name__}", f"an array of tables ([[{self.key(k)}]])")
        return [_Table(self.source, f"{self.key(k)}[{i}]", t) for i, t in enumerate(v)]


def _urdf(t: _Table) -> tuple[str, Path | None]:
    """The ``urdf`` key: its text, and the file it names (None only without pybullet_data,
    on a robot host, where the supervisor resolves it)."""
    ref = t.string("urdf", what="a URDF path (relative to the world file) or a "
                                "pybullet_data name")
    base = Path(t.source).parent if t.source.endswith(".toml") else None
    found = resolve_urdf(ref, base)
    if found is None and _has_pybullet_data():
        t.fail("urdf", f"{ref!r}: no such file beside the world file nor in pybullet_data",
               "a URDF path relative to the world file, or a pybullet_data name")
    return ref, found


def _has_pybullet_data() -> bool:
    import importlib.util

    return importlib.util.find_spec("pybullet_data") is not None
