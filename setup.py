"""Build hook: a wheel of railfw ships the repository's ``conf/`` as ``railfw/conf/``.

Everything else is declared in ``pyproject.toml``. The top-level ``conf/`` stays the single source
of the presets: ``build_py`` copies it into the build tree of the package (a wheel, ``pip install
.``; an sdist carries ``conf/`` through ``MANIFEST.in``), and an editable install copies nothing and
keeps reading the checkout's ``conf/`` (:mod:`railfw.config.location`).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

#: the configuration tree of the source tree (the checkout, or an unpacked sdist)
CONF = Path(__file__).resolve().parent / "conf"
#: where it goes inside the package
TARGET = Path("railfw") / "conf"


def _config_files() -> list[Path]:
    """The files of ``conf/`` to ship, relative to it: no hidden files, no bytecode."""
    return sorted(
        p.relative_to(CONF) for p in CONF.rglob("*")
        if p.is_file() and not any(part.startswith(".") or part == "__pycache__" for part in p.relative_to(CONF).parts)
    )


class build_py_with_conf(build_py):  # noqa: N801 - a setuptools command class
    """``build_py`` that also copies ``conf/`` to ``railfw/conf/`` of the build tree (not when editable)."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        if not (CONF / "config.yaml").is_file():
            raise SystemExit(f"setup.py: {CONF / 'config.yaml'} is missing: a wheel without its configuration "
                             "would not run")
        target = Path(self.build_lib) / TARGET
        if target.exists():
            shutil.rmtree(target)  # a preset removed from conf/ must not survive in a reused build tree
        for name in _config_files():
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(CONF / name, target / name)

    def get_outputs(self, include_bytecode: bool = True) -> list[str]:
        outputs = super().get_outputs(include_bytecode)
        if getattr(self, "editable_mode", False) or not CONF.is_dir():
            return outputs
        return [*outputs, *(str(Path(self.build_lib) / TARGET / name) for name in _config_files())]


setup(cmdclass={"build_py": build_py_with_conf})
