"""Layering rules: physics kernels, models and solvers are free of I/O, config and tracking libraries."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "railfw"
PURE = ["kernels", "models", "solvers", "interfaces.py", "params.py", "assembly/frequency.py"]
FORBIDDEN = {"mlflow", "hydra", "omegaconf", "joblib", "matplotlib", "xarray", "tqdm"}
#: the one module allowed to import each infrastructure library
OWNER = {"mlflow": {"tracking.py"}, "joblib": {"sweep.py"}}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def _files(entry: str) -> list[Path]:
    target = PACKAGE / entry
    return sorted(target.rglob("*.py")) if target.is_dir() else [target]


@pytest.mark.parametrize("entry", PURE)
def test_physics_code_imports_no_infrastructure(entry):
    for path in _files(entry):
        bad = _imports(path) & FORBIDDEN
        assert not bad, f"{path.relative_to(PACKAGE)} imports {sorted(bad)}"


@pytest.mark.parametrize("library", sorted(OWNER))
def test_each_infrastructure_library_has_one_home(library):
    users = {p.name for p in PACKAGE.rglob("*.py") if library in _imports(p)}
    assert users <= OWNER[library], f"{library} imported by {sorted(users - OWNER[library])}"
