"""Register plugin classes that are not pip-installed, for a test: a temporary distribution on sys.path."""

from __future__ import annotations

import importlib
import sys
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from railfw import registry

__all__ = ["temporary_plugin"]


@contextmanager
def temporary_plugin(folder: str | Path, distribution: str, files: Mapping[str, str],
                     entry_points: Mapping[str, Mapping[str, str]]) -> Iterator[Path]:
    """Write ``files`` (path relative to ``folder`` -> text, e.g. ``{"my_rails/__init__.py": ...}``)
    and a ``<distribution>-0.dist-info`` declaring ``entry_points`` (group -> {name: target}, e.g.
    ``{"railfw.rails": {"my_rail": "my_rails:MyRail"}}``, or a ``railfw.config`` package) into
    ``folder``, put it first on ``sys.path`` and refresh the registry and the config search path;
    undo all of it on exit. The plugins are then registered exactly as if the distribution were
    installed (``railfw-plugins`` run by this process lists them)."""
    from railfw.config import location

    site = Path(folder)
    site.mkdir(parents=True, exist_ok=True)
    for relative, text in files.items():
        (site / relative).parent.mkdir(parents=True, exist_ok=True)
        (site / relative).write_text(text, encoding="utf-8")
    modules = {Path(relative).parts[0].removesuffix(".py") for relative in files}
    info = site / f"{distribution.replace('-', '_')}-0.dist-info"
    info.mkdir(exist_ok=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {distribution}\nVersion: 0\n", encoding="utf-8")
    lines = [f"[{group}]\n" + "".join(f"{name} = {target}\n" for name, target in names.items())
             for group, names in entry_points.items()]
    (info / "entry_points.txt").write_text("\n".join(lines), encoding="utf-8")
    sys.path.insert(0, str(site))
    importlib.invalidate_caches()
    registry.refresh()
    location.refresh()
    try:
        yield site
    finally:
        sys.path.remove(str(site))
        for module in [m for m in sys.modules if m.split(".")[0] in modules]:
            del sys.modules[module]
        importlib.invalidate_caches()
        registry.refresh()
        location.refresh()
