"""Where railfw's configuration tree is, and the config groups that plugin packages add to it.

The single source of the presets is the repository's top-level ``conf/`` folder. A wheel (``pip
install .``, ``pip wheel .``) ships a copy of it as ``railfw/conf/`` inside the package (the build
hook in ``setup.py`` copies it); a checkout on ``sys.path`` or an editable install reads ``conf/``
beside the package. :func:`config_dir` is the first of the two that holds ``config.yaml``.

Plugin config groups: a distribution lists, in the entry-point group :data:`ENTRY_POINT_GROUP`
(``railfw.config``), packages whose folders hold config files laid out like ``conf/``::

    [project.entry-points."railfw.config"]
    euler_bernoulli = "railfw_euler_bernoulli.conf"     # .../railfw_euler_bernoulli/conf/rail/euler_bernoulli.yaml

The value is a dotted package name (no ``:attr``); its folder is found without importing the
plugin's code. railfw appends these folders to Hydra's config search path, after ``conf/``, in
the order of (distribution, entry-point name): :func:`register_search_path` registers a Hydra
``SearchPathPlugin`` in this process (:mod:`railfw.config.searchpath`) that adds them to every
search path whose primary (``main``) folder is :func:`config_dir`; :func:`railfw.compose` and the
``railfw`` command call it before Hydra composes. The built-in presets are found first, so a plugin
adds options (``railfw rail=euler_bernoulli``) and never replaces a file of ``conf/``: such a file,
a plugin's ``config.yaml`` and a file that an earlier plugin already provides are ignored with a
warning. The folders come from installed distributions' metadata only: the command line cannot
add one (``hydra.searchpath`` overrides stay refused by :mod:`railfw.config.overrides`), and the
config files of an installed plugin are trusted like its code.

Hydra is imported only by :func:`register_search_path` (this module is read at ``railfw.api``'s
import, also in worker processes).
"""

from __future__ import annotations

import functools
import importlib.util
import re
import warnings
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path

__all__ = [
    "ENTRY_POINT_GROUP", "PACKAGE_CONFIG", "CHECKOUT_CONFIG", "PluginConfig", "config_dir", "plugin_configs",
    "config_dirs", "search_path", "is_config_dir", "register_search_path", "refresh",
]

#: entry-point group of the plugin config folders
ENTRY_POINT_GROUP = "railfw.config"
#: the copy of ``conf/`` inside an installed wheel
PACKAGE_CONFIG = Path(__file__).resolve().parents[1] / "conf"
#: ``conf/`` beside the package in a checkout (editable install, or the checkout on ``sys.path``)
CHECKOUT_CONFIG = Path(__file__).resolve().parents[2] / "conf"
#: the primary config file of the tree
PRIMARY = "config.yaml"
#: Hydra's search-path provider name of a plugin folder (``railfw --info searchpath`` shows it)
PROVIDER_PREFIX = "railfw.config"

_PACKAGE_NAME = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*")


def config_dir() -> Path:
    """railfw's configuration tree: the wheel's ``railfw/conf/`` if it holds ``config.yaml``,
    else the checkout's ``conf/`` (which an error message then names, if it is missing too)."""
    return PACKAGE_CONFIG if (PACKAGE_CONFIG / PRIMARY).is_file() else CHECKOUT_CONFIG


@dataclass(frozen=True)
class PluginConfig:
    """One plugin config folder: entry-point name, its distribution, the package it names, its folder."""

    name: str
    distribution: str
    package: str
    folder: Path

    @property
    def provider(self) -> str:
        """Hydra's provider name of the folder."""
        return f"{PROVIDER_PREFIX}:{self.distribution}:{self.name}"


def _package_folder(package: str) -> Path | None:
    """The folder of dotted ``package``, located without running the plugin's code: the top-level
    package's spec (found, not imported) and the rest of the name as sub-folders."""
    top, *rest = package.split(".")
    try:
        spec = importlib.util.find_spec(top)
    except (ImportError, ValueError):
        return None
    for location in (spec.submodule_search_locations or []) if spec is not None else []:
        folder = Path(location, *rest)
        if folder.is_dir():
            return folder.resolve()
    return None


def _config_files(folder: Path) -> set[str]:
    """The config files under ``folder``, relative POSIX paths (``rail/x.yaml``)."""
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*.yaml") if p.is_file()}


@functools.cache
def plugin_configs() -> tuple[PluginConfig, ...]:
    """The config folders of the installed plugins, in search-path order (cached; :func:`refresh`).

    An entry that names no package folder is skipped with a warning; so are the files of a folder
    that ``conf/`` or an earlier plugin folder already provides (the first one found is used).
    """
    found: list[PluginConfig] = []
    entries = sorted(entry_points().select(group=ENTRY_POINT_GROUP),
                     key=lambda ep: (getattr(getattr(ep, "dist", None), "name", "") or "", ep.name))
    seen_dists: set[tuple[str, str]] = set()
    for ep in entries:
        dist = getattr(getattr(ep, "dist", None), "name", None) or "unknown distribution"
        if (dist, ep.name) in seen_dists:  # the same distribution found twice on sys.path: its first copy
            continue
        seen_dists.add((dist, ep.name))
        package = ep.value.strip()
        where = f"{ENTRY_POINT_GROUP}: {dist} ({ep.name} = {package!r})"
        if not _PACKAGE_NAME.fullmatch(package):
            warnings.warn(f"{where}: not a dotted package name (a folder of config files); skipped",
                          RuntimeWarning, stacklevel=2)
            continue
        folder = _package_folder(package)
        if folder is None:
            warnings.warn(f"{where}: no such package folder; skipped", RuntimeWarning, stacklevel=2)
            continue
        found.append(PluginConfig(ep.name, dist, package, folder))
    _warn_hidden(found)
    return tuple(found)


def _warn_hidden(found: list[PluginConfig]) -> None:
    """Warn about the plugin files that Hydra never reads: shadowed by ``conf/`` or an earlier plugin."""
    provided = {name: f"the built-in conf/{name}" for name in _config_files(config_dir())}
    for plugin in found:
        files = _config_files(plugin.folder)
        if PRIMARY in files:
            warnings.warn(f"{ENTRY_POINT_GROUP}: {plugin.distribution}'s {PRIMARY} ({plugin.folder}) is ignored: "
                          "the primary config is railfw's", RuntimeWarning, stacklevel=3)
        for name in sorted(files - {PRIMARY}):
            if name in provided:
                warnings.warn(f"{ENTRY_POINT_GROUP}: {plugin.distribution}'s {name} is ignored: {provided[name]} "
                              "is used (a plugin adds config options, it does not replace them)",
                              RuntimeWarning, stacklevel=3)
            else:
                provided[name] = f"{plugin.distribution}'s {name}"


def config_dirs() -> list[Path]:
    """Every folder of config files, in Hydra's search order: :func:`config_dir`, then the plugins'."""
    return [config_dir(), *(plugin.folder for plugin in plugin_configs())]


def search_path() -> list[tuple[str, str]]:
    """(provider, path) of each plugin folder, as appended to Hydra's search path."""
    return [(plugin.provider, f"file://{plugin.folder}") for plugin in plugin_configs()]


def is_config_dir(path: str) -> bool:
    """Whether Hydra search-path entry ``path`` (``file://`` or plain) is :func:`config_dir`."""
    if "://" in path and not path.startswith("file://"):  # pkg://, structured://
        return False
    plain = path.removeprefix("file://")
    try:
        return Path(plain).resolve() == config_dir().resolve()
    except OSError:
        return False


def register_search_path() -> None:
    """Have Hydra append the plugin config folders to the search path of railfw's configuration
    (in this process; idempotent). Call it before Hydra builds a search path (``hydra.main``,
    ``initialize_config_dir``)."""
    from hydra.core.plugins import Plugins

    from railfw.config.searchpath import PluginConfigSearchPath

    Plugins.instance().register(PluginConfigSearchPath)


def refresh() -> None:
    """Forget the discovered plugin config folders (after installing a plugin in a running process)."""
    plugin_configs.cache_clear()
