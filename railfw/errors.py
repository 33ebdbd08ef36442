"""Exceptions of railfw: every message names the offending key, its value and what is allowed.

A message quotes what it was given -- a value, a file's header -- only as a short, safe excerpt
(:func:`excerpt`, :func:`shortened`): at most :data:`EXCERPT_CHARS` characters, control and other
unprintable characters escaped, "…" where something was left out. So an error line stays one
line, short, and never writes a file's bytes (terminal escapes, a megabyte without newlines) to
the terminal; every :class:`RailfwError` message is one line of at most :data:`MESSAGE_CHARS`.
"""

from __future__ import annotations

import reprlib

__all__ = ["EXCERPT_CHARS", "EXPECTED_CHARS", "MESSAGE_CHARS", "excerpt", "shortened", "printable", "RailfwError",
           "ConfigError", "PluginError", "ModelDomainError", "ResultFileError"]

#: the longest excerpt of a value or of a file's text in a message, quotes and "…" included
EXCERPT_CHARS = 80
#: the longest "what is allowed" part of a :class:`ConfigError` (it may quote a file's header)
EXPECTED_CHARS = 600
#: the longest message of any :class:`RailfwError` (a plugin name of 100 kB in a PluginError: cut)
MESSAGE_CHARS = 1000


class _ConfigRepr(reprlib.Repr):
    """reprlib's bounded repr, with None, True and False as a configuration writes them: null, true, false."""

    def repr1(self, x: object, level: int) -> str:
        if x is None:
            return "null"
        if isinstance(x, bool) or (type(x).__module__ == "numpy" and type(x).__name__ in ("bool", "bool_")):
            return "true" if x else "false"
        return super().repr1(x, level)


_REPR = _ConfigRepr()
_REPR.maxlevel, _REPR.maxdict, _REPR.maxlist, _REPR.maxtuple, _REPR.maxset = 4, 12, 24, 24, 24
_REPR.maxstring = _REPR.maxlong = _REPR.maxother = 4 * EXCERPT_CHARS  # then cut to EXCERPT_CHARS below


def printable(text: str) -> str:
    """``text`` with every unprintable character (newline, tab, ESC, NUL, bidi controls, ...)
    written as its Python escape (``\\n``, ``\\x1b``, ``\\u202e``)."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def _shorten(text: str, limit: int) -> str:
    """``text`` cut to ``limit`` characters, its middle replaced by "…" (a path keeps its file name)."""
    if len(text) <= limit:
        return text
    head = (limit - 1) * 2 // 3
    tail = limit - 1 - head
    return f"{text[:head]}…{text[len(text) - tail:]}" if tail > 0 else f"{text[:limit - 1]}…"


def excerpt(value: object, limit: int = EXCERPT_CHARS) -> str:
    """A short, safe quotation of ``value`` for a message: its ``repr`` (a string in quotes; None,
    True and False as the configuration writes them: null, true, false, also inside lists), bounded
    (huge numbers, lists and strings are not written out in full), unprintable characters escaped,
    at most ``limit`` characters ("…" marks the cut)."""
    try:
        text = _REPR.repr(value)
    except Exception:  # noqa: BLE001 - a broken __repr__ must not hide the error being reported
        text = f"<{type(value).__name__}>"
    return _safe(text, limit)


def shortened(text: object, limit: int = EXCERPT_CHARS) -> str:
    """``str(text)`` as a safe excerpt without quotes (a file's header, a CSV row in a message):
    unprintable characters escaped, at most ``limit`` characters ("…" marks the cut)."""
    return _safe(str(text), limit)


def _safe(text: str, limit: int) -> str:
    """:func:`printable`, then at most ``limit`` characters (a huge text is cut before it is escaped)."""
    return _shorten(printable(_shorten(text, 4 * limit)), limit)


class RailfwError(Exception):
    """Base class of all railfw errors. Its message is one line of at most :data:`MESSAGE_CHARS`
    characters, unprintable characters escaped (whatever a subclass or a plugin put in it)."""

    def __str__(self) -> str:
        return _safe(super().__str__(), MESSAGE_CHARS)


class ConfigError(RailfwError, ValueError):
    """A configuration value is missing, of the wrong kind or physically implausible.

    The message is ``key=value: expected``: ``value`` as an :func:`excerpt`, ``expected`` with
    unprintable characters escaped and at most :data:`EXPECTED_CHARS` characters; the attributes
    keep what was given.
    """

    def __init__(self, key: str, value: object, expected: str) -> None:
        self.key = key
        self.value = value
        self.expected = expected
        super().__init__(f"{_safe(str(key), 2 * EXCERPT_CHARS)}={excerpt(value)}: "
                         f"{_safe(str(expected), EXPECTED_CHARS)}")


class PluginError(RailfwError, LookupError):
    """A plugin name is unknown or a plugin does not fulfil its interface."""


class ModelDomainError(RailfwError, ValueError):
    """A model was asked for something outside its domain of validity."""


class ResultFileError(RailfwError, OSError):
    """A result file cannot be read back: not NetCDF, truncated, or its data fail their checksums."""
