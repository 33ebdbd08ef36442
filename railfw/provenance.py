"""Global attributes recording what produced a result: versions, plugins, configuration."""

from __future__ import annotations

import json
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import xarray as xr

from railfw import registry
from railfw.results import config_hash, validate_dataset

__all__ = ["stamp", "plugin_versions"]


def plugin_versions() -> dict[str, str]:
    """Distribution name -> version of every distribution providing railfw plugins."""
    return registry.distributions()


def stamp(ds: xr.Dataset, config: dict[str, Any]) -> xr.Dataset:
    """Add provenance attributes and check the result schema."""
    try:
        railfw_version = version("railfw")
    except PackageNotFoundError:  # running from a source tree without installation
        railfw_version = "unknown"
    ds.attrs.update(
        railfw_version=railfw_version,
        plugins=json.dumps(plugin_versions(), sort_keys=True),
        config=json.dumps(config, sort_keys=True, default=str),
        config_hash=config_hash(config),
        conventions="SI units; exp(+i omega t); receptance = displacement/force",
    )
    validate_dataset(ds)
    return ds
