"""Global attributes recording what produced a result: versions, source revision, plugins, configuration."""

from __future__ import annotations

import functools
import json
import subprocess
from collections.abc import Mapping
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import xarray as xr

from railfw import registry
from railfw.results.netcdf import config_hash, validate_dataset

__all__ = ["stamp", "recorded", "plugin_versions", "source_revision", "package_version"]

_SOURCE = Path(__file__).resolve().parent


def plugin_versions() -> dict[str, str]:
    """Distribution name -> version of every distribution providing railfw plugins."""
    return registry.distributions()


@functools.cache
def package_version() -> str:
    """Installed version of railfw, or "unknown" when run from a source tree without installation.
    Read once per process (the metadata lookup scans every installed distribution; see
    docs/performance.md, "Small fixed costs quoted in the code")."""
    try:
        return version("railfw")
    except PackageNotFoundError:
        return "unknown"


@functools.cache
def source_revision() -> str:
    """The code that computed a result: ``git describe --always --dirty`` of railfw's checkout, if it
    is one, else ``railfw <version>``. Computed once per process."""
    try:
        done = subprocess.run(
            ["git", "-C", str(_SOURCE), "describe", "--always", "--dirty", "--tags"],
            capture_output=True, text=True, timeout=5, check=False,
        )
    except (OSError, subprocess.SubprocessError):
        done = None
    if done is not None and done.returncode == 0 and done.stdout.strip():
        return f"git {done.stdout.strip()}"
    return f"railfw {package_version()}"


def recorded(config: Mapping[str, Any]) -> Any:
    """The form of ``config`` to store: its own ``recorded()`` where it has one (the
    configurations :func:`railfw.api.prepare` makes: values from the environment as ``<env:X>``, no
    user-info in URIs; :mod:`railfw.config.resolve`), else ``config`` itself."""
    record = getattr(config, "recorded", None)
    return record() if callable(record) else config


def stamp(ds: xr.Dataset, config: Mapping[str, Any]) -> xr.Dataset:
    """Add provenance attributes and check the result schema.

    The ``config`` attribute holds the configuration as recorded (:func:`recorded`); the
    ``config_hash`` is that of the values computed with."""
    ds.attrs.update(
        railfw_version=package_version(),
        source_revision=source_revision(),
        plugins=json.dumps(plugin_versions(), sort_keys=True),
        config=json.dumps(recorded(config), sort_keys=True, default=str),
        config_hash=config_hash(config),
        conventions="SI units; exp(+i omega t); receptance = displacement/force",
    )
    validate_dataset(ds)
    return ds
