"""The house plan (docs/design.md, "Layers"): each layer imports only the layers below it.

The layers, lowest first, by folder (``railfw/<folder>/``) or top-level module:

=====  ===========================================================  =====================================
rank   where                                                        what
=====  ===========================================================  =====================================
0      ``errors``, ``suggest``                                      exceptions, "did you mean"
1      ``kernels/``                                                 pure numpy physics
2      ``plausibility``, ``interfaces``, ``parameter_tables``,      the plugin-author API
       ``registry``; then ``params`` (2.5, reads plausibility)
3      ``models/``, ``solvers/``                                    built-in plugins; solvers (apart)
4      ``assembly/``                                                config nodes -> track problems
5      ``parallel/``                                                maps over the cores (joblib)
6      ``studies/``                                                 a plan per study, one shared engine
7      ``results/``, ``config/``                                    files, provenance, plots; validation
8      ``api``                                                      the user API: compose, prepare, run
8.5    ``testing/``                                                 the plugins' conformance suite (pytest)
9      ``app/``                                                    the command line, tracking, workers
10     ``__main__``                                                 ``python -m railfw``
=====  ===========================================================  =====================================

An import may reach any lower rank; within a rank only its own folder (``models`` and ``solvers``
do not import each other, nor ``results`` and ``config``). ``kernels`` and ``models`` are pure:
no I/O, configuration, tracking or plotting library. No module imports a private name (``_x``)
or a private module from another package of railfw. Imports inside functions count as well
(a deferred import is still a dependency).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "railfw"

#: layer of each top-level module or folder of railfw
RANKS: dict[str, float] = {
    "errors": 0, "suggest": 0,
    "kernels": 1,
    "plausibility": 2, "interfaces": 2, "parameter_tables": 2, "registry": 2, "params": 2.5,
    "models": 3, "solvers": 3,
    "assembly": 4,
    "parallel": 5,
    "studies": 6,
    "results": 7, "config": 7,
    "api": 8, "testing": 8.5,
    "app": 9, "__main__": 10,
}
#: the package itself (``railfw/__init__.py``): lazy names only, imports nothing at import time
TOP = "__init__"
#: the physics: free of I/O, configuration, tracking, plotting and parallel libraries
PURE = ("kernels", "models", "solvers")
FORBIDDEN_IN_PURE = {"mlflow", "hydra", "omegaconf", "joblib", "matplotlib", "xarray", "tqdm", "pandas", "h5py",
                     "h5netcdf", "dask", "submitit"}
#: the one layer allowed to import each infrastructure library
OWNER = {"mlflow": {"app"}, "joblib": {"parallel"}, "hydra": {"api", "app", "config"}, "matplotlib": {"results", "app"},
         "dask": {"parallel"}, "distributed": {"parallel"}}


def _layer(module: str) -> str | None:
    """The layer key of a dotted railfw module name (``railfw.models.rails.x`` -> ``models``)."""
    parts = module.split(".")
    if parts[0] != "railfw":
        return None
    return parts[1] if len(parts) > 1 else TOP


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _resolve(path: Path, node: ast.ImportFrom) -> str:
    """The absolute module of a (possibly relative) ``from ... import``."""
    if node.level == 0:
        return node.module or ""
    base = _module_name(path).split(".")
    if path.name != "__init__.py":
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join([*base, *([node.module] if node.module else [])])


def imports(path: Path, text: str | None = None) -> list[tuple[str, list[str], int]]:
    """(module, imported names, line) of every import statement in ``path`` (or of ``text``, as if
    it stood at ``path``), nested ones included."""
    found = []
    for node in ast.walk(ast.parse(path.read_text() if text is None else text)):
        if isinstance(node, ast.Import):
            found += [(alias.name, [], node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            found.append((_resolve(path, node), [alias.name for alias in node.names], node.lineno))
    return found


def sources() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def _own_layer(path: Path) -> str:
    return _layer(_module_name(path)) or TOP


def layer_violations(files: list[Path], texts: dict[Path, str] | None = None) -> list[str]:
    """Every import of railfw that climbs a layer or crosses to a sibling layer (``texts``: the
    source of a path instead of its file)."""
    bad = []
    for path in files:
        own = _own_layer(path)
        if own == TOP:
            continue
        for module, names, line in imports(path, (texts or {}).get(path)):
            targets = [module] if module != "railfw" else [f"railfw.{n}" for n in names]
            for target in targets:
                layer = _layer(target)
                if layer is None or layer == TOP or layer == own:
                    continue
                if layer not in RANKS:
                    bad.append(f"{path.relative_to(PACKAGE)}:{line} imports {target}: not a declared layer")
                elif RANKS[layer] >= RANKS[own]:
                    bad.append(f"{path.relative_to(PACKAGE)}:{line} ({own}, rank {RANKS[own]}) imports {target} "
                               f"({layer}, rank {RANKS[layer]})")
    return bad


def private_violations(files: list[Path], texts: dict[Path, str] | None = None) -> list[str]:
    """Imports of a private name or private module of another railfw package."""
    bad = []
    for path in files:
        own_package = _module_name(path).rsplit(".", 1)[0] if path.name != "__init__.py" else _module_name(path)
        for module, names, line in imports(path, (texts or {}).get(path)):
            if not module.startswith("railfw"):
                continue
            target_package = module if (PACKAGE.parent / module.replace(".", "/")).is_dir() else module.rsplit(".", 1)[0]
            if target_package == own_package:
                continue
            private = [n for n in names if n.startswith("_") and not n.startswith("__")]
            private += [m for m in module.split(".") if m.startswith("_") and not m.startswith("__")]
            if private:
                bad.append(f"{path.relative_to(PACKAGE)}:{line} imports private {private} from {module}")
    return bad


def _third_party(path: Path) -> set[str]:
    return {module.split(".")[0] for module, _, _ in imports(path) if module and not module.startswith("railfw")}


def test_every_folder_and_top_level_module_is_a_declared_layer():
    entries = {p.stem if p.is_file() else p.name for p in PACKAGE.iterdir()
               if (p.is_dir() and (p / "__init__.py").exists()) or p.suffix == ".py"}
    assert entries - {TOP} <= set(RANKS), f"undeclared: {sorted(entries - {TOP} - set(RANKS))}"


def test_top_level_holds_only_the_public_and_plugin_author_modules():
    top = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert len(top) <= 11, top


def test_no_import_climbs_a_layer():
    assert layer_violations(sources()) == []


def test_no_private_name_crosses_a_package():
    assert private_violations(sources()) == []


@pytest.mark.parametrize("layer", PURE)
def test_physics_imports_no_infrastructure(layer):
    for path in sorted((PACKAGE / layer).rglob("*.py")):
        bad = _third_party(path) & FORBIDDEN_IN_PURE
        assert not bad, f"{path.relative_to(PACKAGE)} imports {sorted(bad)}"


@pytest.mark.parametrize("library", sorted(OWNER))
def test_each_infrastructure_library_has_one_home(library):
    users = {_own_layer(p) for p in sources() if library in _third_party(p)}
    assert users <= OWNER[library], f"{library} imported by {sorted(users - OWNER[library])}"


def test_dask_is_imported_by_its_backend_module_only():
    users = {p.relative_to(PACKAGE).as_posix() for p in sources() if _third_party(p) & {"dask", "distributed"}}
    assert users == {"parallel/dask_map.py"}, users


def test_the_package_imports_nothing_at_import_time():
    tree = ast.parse((PACKAGE / "__init__.py").read_text())
    assert not [n for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom) and getattr(n, "module", "") not in ("__future__", "typing")]


# --- the checks themselves fail on the imports they exist to catch ------------------------------


def _at(relative: str) -> Path:
    return PACKAGE / relative  # a place inside the package, never written: only its layer counts


@pytest.mark.parametrize(("where", "text", "expected"), [
    ("kernels/x.py", "from railfw.solvers.base import TrackProblem\n", "imports railfw.solvers.base"),
    ("models/rails/x.py", "from railfw.solvers import wave\n", "(models, rank 3) imports railfw.solvers"),
    ("assembly/x.py", "def f():\n    from railfw.parallel.sweep import map_chunks\n", "imports railfw.parallel.sweep"),
    ("studies/x.py", "from railfw import results\n", "imports railfw.results"),
    ("studies/x.py", "from railfw.config.validation import validate\n", "imports railfw.config.validation"),
    ("results/x.py", "from railfw.config import validation\n", "imports railfw.config"),
    ("solvers/x.py", "from .. import api\n", "imports railfw.api"),
])
def test_a_climbing_import_is_caught(where, text, expected):
    path = _at(where)
    found = layer_violations([path], {path: text})
    assert any(expected in line for line in found), found


def test_a_private_import_across_packages_is_caught():
    path = _at("studies/x.py")
    text = "from railfw.solvers.discrete import _green_at\nfrom railfw.models.radiation import _air\n"
    found = private_violations([path], {path: text})
    assert len(found) == 2 and "_green_at" in found[0] and "_air" in found[1], found


def test_a_downward_import_passes():
    path = _at("studies/x.py")
    text = "from railfw.solvers.base import TrackProblem\nfrom railfw.kernels.bands import band_average\nfrom . import engine\n"
    assert layer_violations([path], {path: text}) == [] and private_violations([path], {path: text}) == []
