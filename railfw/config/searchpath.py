"""The Hydra ``SearchPathPlugin`` that appends the plugin config folders (:mod:`railfw.config.location`).

Registered in-process by :func:`railfw.config.location.register_search_path`; it changes only a
search path whose primary (``main``) folder is railfw's configuration tree, so other Hydra
applications in the same process are left as they are.
"""

from __future__ import annotations

from hydra.core.config_search_path import ConfigSearchPath
from hydra.plugins.search_path_plugin import SearchPathPlugin

from railfw.config import location

__all__ = ["PluginConfigSearchPath"]


class PluginConfigSearchPath(SearchPathPlugin):
    """Append each installed plugin's config folder after railfw's ``conf/`` (built-ins first)."""

    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        elements = search_path.get_path()
        if not any(e.provider == "main" and e.path is not None and location.is_config_dir(e.path) for e in elements):
            return
        present = {e.path for e in elements}
        for provider, path in location.search_path():
            if path not in present:
                search_path.append(provider, path)
