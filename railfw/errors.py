"""Exceptions of railfw: every message names the offending key, its value and what is allowed."""

from __future__ import annotations


class RailfwError(Exception):
    """Base class of all railfw errors."""


class ConfigError(RailfwError, ValueError):
    """A configuration value is missing, of the wrong kind or physically implausible."""

    def __init__(self, key: str, value: object, expected: str) -> None:
        self.key = key
        self.value = value
        self.expected = expected
        super().__init__(f"{key}={value!r}: {expected}")


class PluginError(RailfwError, LookupError):
    """A plugin name is unknown or a plugin does not fulfil its interface."""


class ModelDomainError(RailfwError, ValueError):
    """A model was asked for something outside its domain of validity."""


class ResultFileError(RailfwError, OSError):
    """A result file cannot be read back: not NetCDF, truncated, or its data fail their checksums."""
