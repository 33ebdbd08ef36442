"""Property-based fuzzing of configurations: every input either fails with a ConfigError-style message
naming a key, or gives a finite, passive result.

The base configs are composed once and mutated as plain dicts (``run_study`` accepts a mapping).
``RAILFW_FUZZ_EXAMPLES`` sets the number of examples (default 60, a minute at most).
"""

from __future__ import annotations

import copy
import math
import os
import re
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import railfw
from railfw.api import resolved_config
from railfw.errors import RailfwError

EXAMPLES = int(os.environ.get("RAILFW_FUZZ_EXAMPLES", "60"))
#: a railfw error message starts with the full dotted key and ``=``
KEY_MESSAGE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)*=")
#: data variables that may carry NaN as a flag: none (bands without a frequency point are dropped)
NAN_FLAGGED: frozenset[str] = frozenset()

PRESETS = {
    "ch5_timoshenko": "ch5_ballasted",
    "uic60_double": "ch2_ballasted",
    "uic60_lateral": "ch3_lateral",
}
CHOICES = {
    ("study", "excitation"): ["midspan", "sleeper", "quarter", ""],
    ("study", "name"): ["receptance", "dispersion", "excitation_comparison", "noise"],
    ("track", "support"): ["discrete", "continuous", "floating"],
    ("track", "law"): ["pad_sleeper_ballast", "springs"],
    ("frequency", "spacing"): ["linear", "log", "Log"],
    ("solver", "name"): ["auto", "wave", "dense", "fast"],
    ("solver", "far_field"): ["free", "periodic", "none"],
    ("solver", "symmetry"): ["auto", "off", "on"],
    ("rail", "model"): ["timoshenko", "double_timoshenko", "multi_beam", "euler_bernoulli", "timoshenk"],
    ("progress",): ["auto", "true", "false", "foo"],
}

STUDIES = ("receptance", "dispersion", "excitation_comparison")
_BASES: dict[tuple[str, str], dict[str, Any]] = {}


def _base(rail: str, study: str = "receptance") -> dict[str, Any]:
    if (rail, study) not in _BASES:
        cfg = railfw.compose([f"rail={rail}", f"track={PRESETS[rail]}", f"study={study}", "n_jobs=1",
                              "tracking.enabled=false", "progress=false", "frequency.num=10", "frequency.stop=1500"])
        _BASES[rail, study] = resolved_config(cfg)
    return copy.deepcopy(_BASES[rail, study])


def _leaves(node: Any, path: tuple = ()) -> list[tuple[tuple, Any]]:
    if isinstance(node, dict):
        return [leaf for key, value in node.items() for leaf in _leaves(value, (*path, key))]
    return [(path, node)]


def _set(cfg: dict, path: tuple, value: Any) -> None:
    node = cfg
    for key in path[:-1]:
        if not isinstance(node.get(key), dict):
            node[key] = {}
        node = node[key]
    node[path[-1]] = value


def _delete(cfg: dict, path: tuple) -> None:
    node = cfg
    for key in path[:-1]:
        if not isinstance(node.get(key), dict):
            return
        node = node[key]
    node.pop(path[-1], None)


def _typo(draw, word: str) -> str:
    if len(word) < 2:
        return word + "x"
    i = draw(st.integers(0, len(word) - 1))
    kind = draw(st.sampled_from(["drop", "double", "swap", "case"]))
    if kind == "drop":
        return word[:i] + word[i + 1:]
    if kind == "double":
        return word[:i] + word[i] + word[i:]
    if kind == "case":
        return word[:i] + word[i].swapcase() + word[i + 1:]
    j = min(i + 1, len(word) - 1)
    chars = list(word)
    chars[i], chars[j] = chars[j], chars[i]
    return "".join(chars) if "".join(chars) != word else word + "s"


def _bad_value(draw, value: Any) -> Any:
    numeric = isinstance(value, int | float) and not isinstance(value, bool)
    options = [
        st.sampled_from([0, 0.0, -1, -1.0, 1e30, -1e30, 1e-30, float("nan"), float("inf"), float("-inf")]),
        st.sampled_from(["abc", "1e8", "false", "", "nan"]),
        st.booleans(),
        st.none(),
        st.integers(-5, 5),
        st.lists(st.floats(-10, 10), max_size=3),
    ]
    if numeric and value:
        options.append(st.floats(-3, 3).map(lambda e: value * 10.0**e))  # unit-style mistakes
        options.append(st.floats(0.5, 2.0).map(lambda f: value * f))  # nearby, often valid
    return draw(st.one_of(options))


@st.composite
def configs(draw) -> tuple[dict, list[str]]:
    rail = draw(st.sampled_from(sorted(PRESETS)))
    study = draw(st.sampled_from(STUDIES))
    cfg = _base(rail, study)
    cfg["frequency"]["num"] = draw(st.integers(1, 20))
    cfg["frequency"]["start"] = draw(st.sampled_from([5.0, 50.0, 100.0]))
    cfg["frequency"]["stop"] = draw(st.sampled_from([100.0, 1500.0, 3000.0, 6000.0]))
    supports = draw(st.integers(40, 160))
    cfg["track"]["num_supports"] = supports
    if study != "dispersion":  # mostly enough supports for the response positions (10 spans beyond)
        cfg["study"]["decay_spans"] = draw(st.integers(1, max(1, (supports - 1) // 2 - 10)))
        cfg["study"]["tdr"] = supports >= 155 and draw(st.booleans())
        if study == "excitation_comparison":
            cfg["study"]["excitations"] = draw(st.sampled_from([["midspan"], ["sleeper"], ["midspan", "sleeper"]]))
    log = [f"rail={rail}", f"study={study}"]
    for _ in range(draw(st.sampled_from([0, 1, 1, 1, 2, 3]))):
        leaves = [leaf for leaf in _leaves(cfg) if leaf[0][0] not in ("paths", "tracking")]
        kind = draw(st.sampled_from(["near", "near", "value", "value", "choice", "delete", "unknown", "typo", "grid"]))
        if kind == "near":  # a valid-looking change of a number: mostly computed
            numbers = [leaf for leaf in leaves if isinstance(leaf[1], float)]
            path, value = draw(st.sampled_from(numbers))
            new = value * draw(st.floats(0.5, 2.0))
            _set(cfg, path, new)
            log.append(f"{'.'.join(map(str, path))}={new!r}")
        elif kind == "value":
            path, value = draw(st.sampled_from(leaves))
            new = _bad_value(draw, value)
            _set(cfg, path, new)
            log.append(f"{'.'.join(map(str, path))}={new!r}")
        elif kind == "choice":
            path = draw(st.sampled_from(sorted(CHOICES)))
            new = draw(st.sampled_from(CHOICES[path]))
            _set(cfg, path, new)
            log.append(f"{'.'.join(path)}={new!r}")
        elif kind == "delete":
            path, _ = draw(st.sampled_from(leaves))
            path = path[: draw(st.integers(1, len(path)))]
            _delete(cfg, path)
            log.append(f"~{'.'.join(map(str, path))}")
        elif kind in ("unknown", "typo"):
            path, value = draw(st.sampled_from(leaves))
            name = _typo(draw, str(path[-1])) if kind == "typo" else draw(st.sampled_from(["foo", "stiff", "x1"]))
            target = (*path[:-1], name)
            if target != path:
                _set(cfg, target, value)
                log.append(f"+{'.'.join(map(str, target))}={value!r}")
        elif isinstance(cfg.get("frequency"), dict):  # a tiny grid (unless the node was deleted or replaced)
            grid = cfg["frequency"]
            grid["num"] = draw(st.integers(1, 3))
            grid["stop"] = draw(st.sampled_from([grid.get("start", 50.0), 60.0, 1e5, 2e5]))
            log.append(f"frequency.num={grid['num']} frequency.stop={grid['stop']}")
    return cfg, log


def _empty_bands(ds) -> np.ndarray:
    """(band,) True where no frequency of the axis lies in the band (edges centre * 10^(+-1/20))."""
    f = ds["frequency"].values
    centre = ds["band"].values
    lower, upper = centre * 10 ** (-1 / 20), centre * 10 ** (1 / 20)
    return ~((f[None, :] >= lower[:, None]) & (f[None, :] < upper[:, None])).any(axis=1)


def _check_result(ds) -> None:
    for name, var in ds.data_vars.items():
        values = np.asarray(var.values)
        if values.dtype.kind not in "fc":
            continue
        bad = ~np.isfinite(values)
        if name in NAN_FLAGGED and "band" in var.dims:  # only bands without data may be NaN (the flag)
            bad &= ~np.broadcast_to(_empty_bands(ds), values.shape)
        assert not bad.any(), f"{name} has non-finite values"
    alpha = np.asarray(ds["receptance"].values).ravel() if "receptance" in ds else np.zeros(0)
    # passivity under exp(+i omega t): the point receptance has Im <= 0 (within round-off)
    assert np.all(alpha.imag <= 1e-9 * np.abs(alpha)), f"active point receptance: max Im {alpha.imag.max():g}"


@settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize=False,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much])
@given(configs())
def test_any_config_fails_with_a_key_or_gives_a_finite_passive_result(case):
    cfg, log = case
    try:
        ds = railfw.run_study(cfg)
    except RailfwError as exc:
        message = str(exc)
        assert KEY_MESSAGE.match(message), f"{log}: error names no config key: {message}"
        event(f"refused: {message.split('=')[0]}")
        return
    _check_result(ds)
    event(f"computed: {ds.attrs['study']}")


def test_the_default_track_is_passive_with_im_alpha_negative():
    """The sign convention the fuzz test relies on, on the default discrete and continuous tracks."""
    for support in ("discrete", "continuous"):
        cfg = _base("ch5_timoshenko")
        cfg["track"]["support"] = support
        ds = railfw.run_study(cfg)
        alpha = ds["receptance"].values
        assert np.all(alpha.imag < 0) and math.isfinite(float(np.abs(alpha).max()))


@pytest.mark.parametrize("value", [float("nan"), "false", True, -1.0])
def test_a_bad_value_of_every_numeric_key_is_refused_by_name(value):
    """Each numeric leaf of the base config, set to an impossible value, is refused with its own key."""
    base = _base("ch5_timoshenko")
    for path, old in _leaves(base):
        if path[0] in ("paths", "tracking") or isinstance(old, bool) or not isinstance(old, int | float):
            continue
        if path == ("n_jobs",) and value == -1.0:  # -1: all cores
            continue
        cfg = copy.deepcopy(base)
        _set(cfg, path, value)
        key = ".".join(path)
        with pytest.raises(RailfwError) as info:
            railfw.run_study(cfg)
        assert str(info.value).startswith(f"{key}="), (key, str(info.value))
