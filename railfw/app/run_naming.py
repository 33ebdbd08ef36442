"""How runs are named in MLflow: the experiment of a run and a short run name from its overrides.

Experiment (``tracking.experiment``, default ``auto``): a name given is used as it is; ``auto``
picks the thesis preset of the run (``+experiment=thesis/fig4_11`` -> ``thesis/fig4_11``), else the
study's name (``receptance``, ``train_noise``, ...). The jobs of a sweep go to the experiment of the
sweep's parent run (:data:`SWEEP_EXPERIMENT_ENV`), so that MLflow nests them under it.

Run name: the command-line overrides that change the result, shortened (:func:`run_name`):
``track.pad.stiffness=344e6`` -> ``pad.stiffness=3.44e8``; the preset itself is left out when it
names the experiment; ``default`` when nothing is left.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

__all__ = ["AUTO", "SWEEP_EXPERIMENT_ENV", "SWEPT_KEYS_ENV", "QUIET_KEYS", "auto_experiment", "settle_experiment",
           "run_name", "short_key", "short_value", "swept_keys"]

#: the value of ``tracking.experiment`` that lets railfw choose the experiment
AUTO = "auto"
#: environment variable carrying a sweep's experiment to its jobs
SWEEP_EXPERIMENT_ENV = "RAILFW_MLFLOW_EXPERIMENT"
#: environment variable carrying the keys a sweep varies (comma-separated) to its jobs' run names
SWEPT_KEYS_ENV = "RAILFW_SWEPT_KEYS"
#: override keys (and their children) that do not change a result: left out of run names and legends
QUIET_KEYS = ("tracking", "paths", "n_jobs", "progress", "hydra")
_MAX_VALUE = 28


def auto_experiment(choices: Mapping[str, Any] | None, study: Any) -> str:
    """The experiment ``auto`` stands for: the preset chosen (``choices["experiment"]``), else the study's name."""
    preset = (choices or {}).get("experiment")
    if preset:
        return str(preset)
    return str(study or "railfw")


def settle_experiment(cfg: Any, choices: Mapping[str, Any] | None) -> str | None:
    """Replace ``tracking.experiment: auto`` in the DictConfig ``cfg`` by the experiment it stands for.

    A sweep's experiment (:data:`SWEEP_EXPERIMENT_ENV`) wins over the job's own choice. Returns the
    name put in, or None where the value was given (or cannot be read): it is left as it is.
    """
    from omegaconf import OmegaConf, open_dict

    tracking = OmegaConf.select(cfg, "tracking", default=None)
    if tracking is None or "experiment" not in tracking:
        return None
    node = tracking._get_node("experiment")
    if node is None or node._is_interpolation() or str(node._value()) != AUTO:
        return None
    name = os.environ.get(SWEEP_EXPERIMENT_ENV) or auto_experiment(
        choices, OmegaConf.select(cfg, "study.name", default=None, throw_on_resolution_failure=False))
    with open_dict(tracking):
        tracking.experiment = name
    return name


def short_key(key: str) -> str:
    """A config key without its top-level node where two levels remain: ``track.pad.stiffness`` ->
    ``pad.stiffness``; ``study.excitation`` stays."""
    parts = key.split(".")
    return ".".join(parts[1:]) if len(parts) >= 3 else key


def _number(text: str) -> float | None:
    try:
        value = float(text)
    except ValueError:
        return None
    return value if value == value and abs(value) != float("inf") else None


def short_value(text: str) -> str:
    """A value as short as it can be shown exactly: ``344e6`` -> ``3.44e8``, ``0.25`` stays, long
    lists and strings are cut to 28 characters (ending with "…")."""
    text = str(text).strip()
    if text in ("True", "False", "None"):  # Python's spelling of a sweep value: YAML's, as typed
        return {"True": "true", "False": "false", "None": "null"}[text]
    value = _number(text)
    if value is not None and not re.fullmatch(r"[+-]?\d+", text):
        if value == 0 or 1e-3 <= abs(value) < 1e4:
            shown = repr(value)
            return shown[:-2] if shown.endswith(".0") else shown
        for digits in range(17):
            mantissa, _, exponent = f"{value:.{digits}e}".partition("e")
            if float(f"{mantissa}e{exponent}") == value:
                return f"{mantissa}e{int(exponent)}"
    return text if len(text) <= _MAX_VALUE else text[: _MAX_VALUE - 1] + "…"


def _quiet(key: str) -> bool:
    return any(key == q or key.startswith(f"{q}.") or key.startswith(f"{q}/") for q in QUIET_KEYS)


def run_name(overrides: Iterable[str], preset_in_experiment: bool = True, job: int | None = None) -> str:
    """A short MLflow run name from Hydra's task ``overrides`` (``key=value`` as typed).

    Left out: the preset (``+experiment=...``) where it names the experiment (``preset_in_experiment``),
    keys that do not change the result (:data:`QUIET_KEYS`). Keys are shortened by :func:`short_key`
    (unless two would then coincide), values by :func:`short_value`; pairs are joined by spaces in
    the order typed. ``job`` (a sweep job's number) is appended as ``#<job>`` where a value was cut,
    so that the jobs of one sweep never share a name. In a sweep's job (:data:`SWEPT_KEYS_ENV` set)
    only the swept keys are shown: the others are the same in every job (the parent's params).
    """
    swept = [k for k in os.environ.get(SWEPT_KEYS_ENV, "").split(",") if k]
    pairs: list[tuple[str, str | None]] = []  # (key, value; None for a deletion without value)
    for override in overrides:
        key, sep, value = str(override).partition("=")
        key = key.lstrip("+~")
        if _quiet(key) or (key == "experiment" and preset_in_experiment and key not in swept):
            continue
        pairs.append((key, value if sep else None))
    # the command line's rewrite of a whole plugin node (``~key`` then ``+key={...}``): the key once, as set
    pairs = [(k, v) for i, (k, v) in enumerate(pairs) if not any(k2 == k for k2, _ in pairs[i + 1:])]
    if swept and any(k in swept for k, _ in pairs):
        pairs = [(k, v) for k, v in pairs if k in swept]
    shortened = [short_key(k) for k, _ in pairs]
    keys = [s if shortened.count(s) == 1 else k for s, (k, _) in zip(shortened, pairs, strict=True)]
    values = [None if v is None else short_value(v) for _, v in pairs]
    parts = [k if v is None else f"{k}={v}" for k, v in zip(keys, values, strict=True)]
    name = " ".join(parts) or "default"
    cut = any(v is not None and v.endswith("…") for v in values)
    return f"{name} #{job}" if cut and job is not None else name


def swept_keys(task_overrides: Sequence[str], sweeper_params: Mapping[str, Any] | None = None) -> dict[str, str]:
    """The keys a sweep varies and their values as given: sweep overrides of the command line
    (``key=a,b``, ``range(...)``, ``choice(...)``) and the preset's ``hydra.sweeper.params``."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    found = {str(k).lstrip("+~"): str(v) for k, v in (sweeper_params or {}).items()}
    for text in task_overrides:
        [override] = OverridesParser.create().parse_overrides([str(text)])
        if override.is_sweep_override():
            found[override.key_or_group] = str(text).partition("=")[2]
    return found
