"""``railfw --help``: every key of the composed configuration with its value, unit and meaning.

The units and meanings are the ``# ...`` comments beside the keys in ``conf/`` (config.yaml and the
chosen options of its groups, then the groups' default options, the experiment presets last), with a
few generic names (:data:`GENERIC`) for keys that no file comments. Hydra prints the help from the
template ``hydra.help.template`` of conf/config.yaml, which holds ``$APP_CONFIG_GROUPS`` (Hydra's list
of the config groups and their options) and ``${railfw_keys:}``, the OmegaConf resolver
:func:`register` installs (:func:`key_listing`). Reading a few YAML files keeps ``--help`` as fast
as composing the configuration.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

__all__ = ["RESOLVER", "GENERIC", "GENERIC_SUFFIXES", "register", "file_comments", "key_comments", "meaning",
           "key_listing", "flat_keys"]

#: the OmegaConf resolver's name, as the help template writes it: ``${railfw_keys:}``
RESOLVER = "railfw_keys"
#: last key name -> meaning, for keys no conf/ file comments
GENERIC: dict[str, str] = {
    "model": "plugin name (railfw-plugins lists them)",
    "name": "plugin name (railfw-plugins lists them)",
    "loss_factor": "loss factor, -",
    "shear_coefficient": "Timoshenko shear coefficient, -",
    "experiment": "MLflow experiment name",
    "enabled": "true | false",
    "num": "number of points",
    "seed": "random seed, an integer >= 0",
    "runs_dir": "run folders and the embedded MLflow store (RAILFW_RUNS_DIR)",
}
#: name ending -> meaning, after :data:`GENERIC` (``head_area``, ``foot_second_moment``)
GENERIC_SUFFIXES: dict[str, str] = {
    "_area": "m^2", "_second_moment": "m^4", "_shear_coefficient": "Timoshenko shear coefficient, -",
    "_loss_factor": "loss factor, -", "_mass": "kg", "_spacing": "m",
}
#: the groups whose comments come last (presets: their comments say why a value, not what it is)
_LAST_GROUPS = ("experiment", "tab8_2")
_LINE = re.compile(r"^(?P<indent> *)(?P<key>[A-Za-z_][\w.-]*):(?P<value>[^#]*?)\s*(?:#\s?(?P<comment>.*))?$")
_PACKAGE = re.compile(r"^#\s*@package\s+(\S+)")


def register() -> None:
    """Install the ``${railfw_keys:}`` resolver of the help template (once per process)."""
    from omegaconf import OmegaConf

    if not OmegaConf.has_resolver(RESOLVER):
        OmegaConf.register_new_resolver(RESOLVER, _resolve, use_cache=False)


def _resolve(*, _root_: Any) -> str:
    from omegaconf import OmegaConf

    choices = OmegaConf.select(_root_, "hydra.runtime.choices", default=None) or {}
    plain = OmegaConf.to_container(_root_, resolve=False)
    plain.pop("hydra", None)
    text = key_listing(plain, key_comments(_config_dirs(), dict(choices)))
    return text.replace("$", "$$")  # Hydra's help passes the template through string.Template


def _config_dirs() -> list[Path]:
    from railfw.config.location import config_dirs

    return list(config_dirs())


def file_comments(path: Path, package: str = "") -> dict[str, str]:
    """Dotted key -> its ``# comment`` in the YAML file ``path``, keys below ``package`` (a ``# @package``
    line of the file wins; ``_global_``: the root). Keys of ``defaults`` and ``hydra`` are left out."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return {}
    for line in lines[:5]:
        match = _PACKAGE.match(line)
        if match:
            package = "" if match.group(1) == "_global_" else match.group(1)
    found: dict[str, str] = {}
    stack: list[tuple[int, str]] = []  # (indent, key) of the open nodes
    for line in lines:
        match = _LINE.match(line)
        if not match or line.lstrip().startswith("-"):
            continue
        indent, key = len(match.group("indent")), match.group("key")
        while stack and stack[-1][0] >= indent:
            stack.pop()
        path_keys = [k for _, k in stack] + [key]
        stack.append((indent, key))
        if path_keys[0] in ("defaults", "hydra"):
            continue
        comment = (match.group("comment") or "").strip()
        if comment:
            full = ".".join([package, *path_keys] if package else path_keys)
            found[full] = comment
    return found


def key_comments(folders: Iterable[Path], choices: Mapping[str, Any]) -> dict[str, str]:
    """Dotted key -> comment over ``config.yaml`` and the group files of ``folders`` (conf/ and the
    plugins' folders): the ``choices`` (group[@package] -> option, Hydra's runtime choices) first,
    then each group's other options, the presets (``experiment``, ``tab8_2``) last."""
    folders = [Path(f) for f in folders]
    comments: dict[str, str] = {}

    def add(found: Mapping[str, str]) -> None:
        for key, text in found.items():
            comments.setdefault(key, text)

    for folder in folders:
        add(file_comments(folder / "config.yaml"))
    chosen = {str(k): str(v) for k, v in choices.items() if v is not None and not str(k).startswith("hydra")}
    ordered = sorted(chosen.items(), key=lambda item: item[0].split("/")[0] in _LAST_GROUPS)
    for group_key, option in ordered:
        group, _, package = group_key.partition("@")
        for folder in folders:
            add(file_comments(folder / group / f"{option}.yaml", package or group.replace("/", ".")))
    for folder in folders:  # every other option of the groups: keys a chosen option leaves uncommented
        for path in sorted(folder.rglob("*.yaml")):
            group = path.parent.relative_to(folder).as_posix()
            if group == "." or group.split("/")[0] in _LAST_GROUPS or group.startswith("hydra"):
                continue
            package = next((p.partition("@")[2] for p in chosen if p.startswith(f"{group}@")), "")
            add(file_comments(path, package or group.replace("/", ".")))
    return comments


def flat_keys(node: Mapping[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    """(dotted key, value) of every leaf of ``node`` (an empty node is a leaf)."""
    rows: list[tuple[str, Any]] = []
    for key, value in node.items():
        full = f"{prefix}{key}"
        if isinstance(value, Mapping) and value:
            rows += flat_keys(value, f"{full}.")
        else:
            rows.append((full, value))
    return rows


def _shown(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, Mapping):
        return "{}"
    text = str(value)
    return text if len(text) <= 40 else text[:37] + "..."


def meaning(key: str, comments: Mapping[str, str]) -> str:
    """The unit and meaning of ``key``: its conf/ comment, else a generic one (:data:`GENERIC`,
    :data:`GENERIC_SUFFIXES`), else ''."""
    last = key.rpartition(".")[2]
    return comments.get(key) or GENERIC.get(last) or next(
        (text for end, text in GENERIC_SUFFIXES.items() if last.endswith(end)), "")


def key_listing(plain: Mapping[str, Any], comments: Mapping[str, str]) -> str:
    """``key = value  meaning`` per key of the (unresolved) configuration ``plain``, by top-level node.

    A node's comment (``track.preload: static wheel loads ...``) heads its keys."""
    rows = flat_keys(plain)
    width = min(44, max(len(f"{k} = {_shown(v)}") for k, v in rows) + 2) if rows else 0
    lines: list[str] = []
    headed: set[str] = set()
    previous = None
    for key, value in rows:
        top = key.split(".")[0] if "." in key else ""
        if top != previous:
            lines.append(f"{top}:" + (f"  # {comments[top]}" if top in comments else "") if top else "top level:")
            previous = top
        parts = key.split(".")
        for depth in range(2, len(parts)):
            node = ".".join(parts[:depth])
            if node in comments and node not in headed:
                headed.add(node)
                lines.append(f"  {node}:  # {comments[node]}")
        text = meaning(key, comments)
        entry = f"  {key} = {_shown(value)}"
        lines.append(f"{entry:<{width}}  {text}".rstrip() if text else entry)
    return "\n".join(lines)
