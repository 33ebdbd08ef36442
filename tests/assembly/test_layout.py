"""Explicit and file layouts (track.layout=explicit|file): the uniform limit, round trips, the mean far field,
and bad layouts refused with the key (and file line)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import railfw
from railfw.assembly.layout import read_layout_file, with_mean_far_field
from railfw.assembly.track import build_track, support_positions
from railfw.errors import ConfigError
from railfw.solvers import WaveScatteringSolver

FAST = ["n_jobs=1", "frequency.num=25", "study.tdr=false", "study.positions=[]", "track.num_supports=40",
        "study.decay_spans=5"]


def _run(*overrides):
    return railfw.run_study(railfw.compose([*FAST, *overrides]))


def _list(z):
    return "[" + ",".join(repr(float(v)) for v in z) + "]"


@pytest.mark.parametrize("far_field", ["periodic", "free"])
@pytest.mark.parametrize("excitation", ["midspan", "sleeper"])
def test_explicit_uniform_layout_is_the_uniform_track(far_field, excitation):
    count = 40 if excitation == "midspan" else 41
    z = support_positions(count, 0.6, excitation)
    common = (f"solver.far_field={far_field}", f"study.excitation={excitation}")
    uniform = _run(*common)
    explicit = _run(*common, "track.layout=explicit", f"track.positions={_list(z)}")
    for name in ("receptance", "decay_rate", "sleeper_receptance"):
        a, b = uniform[name].values, explicit[name].values
        assert np.max(np.abs(a - b) / np.abs(a)) <= 1e-12, name


def _write(path: Path, header: str, rows: list[str]) -> Path:
    path.write_text("\n".join([header, *rows]) + "\n")
    return path


def test_file_layout_round_trip(tmp_path):
    rng = np.random.default_rng(3)
    z = np.sort(support_positions(40, 0.6, "midspan") + rng.uniform(-0.1, 0.1, 40))
    kb = 151e6 * rng.uniform(0.5, 1.5, 40)
    path = _write(tmp_path / "survey.csv", "position,ballast_stiffness",
                  [f"{float(a)!r},{float(b)!r}" for a, b in zip(z, kb, strict=True)])
    positions, columns = read_layout_file(path)
    np.testing.assert_array_equal(positions, z)
    np.testing.assert_array_equal(columns["ballast_stiffness"], kb)
    cfg = railfw.compose([*FAST, "track.layout=file", f"track.layout_file={path}", "solver.far_field=free"])
    problem = build_track(cfg.rail, cfg.track, "midspan", "free")
    np.testing.assert_array_equal(problem.positions, z)
    np.testing.assert_array_equal(problem.values.ballast_stiffness, kb)
    assert np.all(problem.values.pad_stiffness == cfg.track.pad.stiffness)  # missing columns: track.* values
    assert problem.spacing == pytest.approx((z[-1] - z[0]) / 39)
    ds = railfw.run_study(cfg)
    # the same track written back out and read in gives the same numbers
    again = _write(tmp_path / "again.csv", "ballast_stiffness,position",
                   [f"{float(b)!r},{float(a)!r}"
                    for a, b in zip(problem.positions, problem.values.ballast_stiffness, strict=True)])
    ds2 = _run("track.layout=file", f"track.layout_file={again}", "solver.far_field=free")
    np.testing.assert_array_equal(ds["receptance"].values, ds2["receptance"].values)


def test_irregular_layout_far_field_is_the_mean_track(tmp_path):
    """Periodic far field = the layout plus the mean uniform track for ever: compare with a long free layout."""
    rng = np.random.default_rng(5)
    z = np.sort(support_positions(20, 0.6, "midspan") + rng.uniform(-0.15, 0.15, 20))
    kb = 151e6 * rng.uniform(0.5, 1.5, 20)
    path = _write(tmp_path / "l.csv", "position,ballast_stiffness",
                  [f"{float(a)!r},{float(b)!r}" for a, b in zip(z, kb, strict=True)])
    cfg = railfw.compose([*FAST, "track.layout=file", f"track.layout_file={path}"])
    periodic = build_track(cfg.rail, cfg.track, "midspan", "periodic")
    d = (z[-1] - z[0]) / 19
    assert periodic.positions.size == 22
    assert periodic.positions[0] == pytest.approx(z[0] - d) and periodic.positions[-1] == pytest.approx(z[-1] + d)
    assert periodic.values.ballast_stiffness[0] == pytest.approx(kb.mean())
    free = build_track(cfg.rail, cfg.track, "midspan", "free")
    extra = 400  # mean supports beyond each end: the far field's waves have died out at 300-1500 Hz
    left, right = z[0] - d * np.arange(extra, 0, -1), z[-1] + d * np.arange(1, extra + 1)
    mean = free.values.mean()
    long_z = np.concatenate([left, z, right])
    pairs = zip(free.values.fields().values(), mean.fields().values(), strict=True)
    long_values = type(free.values)(*(np.concatenate([np.full(extra, m[0]), np.broadcast_to(v, z.shape),
                                                      np.full(extra, m[0])]) for v, m in pairs))
    long = type(free)(free.rail, free.support_law, long_values, long_z, "discrete", d)
    omega = 2 * np.pi * np.array([300.0, 800.0, 1050.0, 1500.0])
    x = np.array([0.0, 3.0, 7.5])
    a = WaveScatteringSolver("periodic").solve(omega, periodic, x)
    b = WaveScatteringSolver("free").solve(omega, long, x)
    np.testing.assert_allclose(a.transfer, b.transfer, rtol=1e-6)
    c = WaveScatteringSolver("free").solve(omega, free, x)  # without the mean track: visibly different
    assert np.max(np.abs(c.transfer - b.transfer) / np.abs(b.transfer)) > 1e-3
    # the explicit helper is what build_track used
    padded, _ = with_mean_far_field(z, free.values, d, mean)
    np.testing.assert_array_equal(padded, periodic.positions)


BAD_FILES = {
    "unsorted": ("position", ["-0.3", "0.9", "0.3"], "line 4: position 0.3 m is below"),
    "duplicate": ("position", ["-0.3", "0.3", "0.3"], "line 4: position 0.3 m duplicates"),
    "millimetres": ("position", ["-300", "300", "900"], "line 3: spacing 600 m"),
    "nan": ("position", ["-0.3", "nan", "0.9"], "line 3: position nan is not a finite number"),
    "missing column": ("z,ballast_stiffness", ["-0.3,1e8", "0.3,1e8"], "missing column position"),
    "unknown column": ("position,stiffness", ["-0.3,1e8", "0.3,1e8"], "unknown column stiffness"),
    "negative stiffness": ("position,ballast_stiffness", ["-0.3,1e8", "0.3,-1e8"],
                           "line 3: ballast_stiffness -1e+08 must be positive"),
    "stiffness nan": ("position,pad_stiffness", ["-0.3,1e8", "0.3,nan"], "line 3: pad_stiffness nan"),
    "short row": ("position,ballast_stiffness", ["-0.3,1e8", "0.3"], "line 3: 1 values for 2 columns"),
    "not a number": ("position", ["-0.3", "x"], "line 3: not a number"),
    "one side": ("position", ["0.3", "0.9"], "too few supports around the excitation"),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_layout_files_are_refused_with_key_and_line(tmp_path, case):
    header, rows, message = BAD_FILES[case]
    path = _write(tmp_path / "bad.csv", header, rows)
    cfg = railfw.compose([*FAST, "track.layout=file", f"track.layout_file={path}"])
    with pytest.raises(ConfigError) as info:
        railfw.run_study(cfg)
    assert info.value.key == "track.layout_file"
    assert message in str(info.value) and str(path) in str(info.value)


@pytest.mark.parametrize(("positions", "message"), [
    ("[0.3,-0.3]", "below the previous one"),
    ("[-0.3,0.3,0.3]", "duplicates"),
    ("[-300.0,300.0]", "spacing 600 m"),
    ("[-0.3]", "at least two supports"),
    ("[0.3,0.9,1.5]", "too few supports around the excitation"),
    ("0.3", "must be a list"),
])
def test_bad_explicit_positions(positions, message):
    cfg = railfw.compose([*FAST, "track.layout=explicit", f"track.positions={positions}"])
    with pytest.raises(ConfigError, match=message) as info:
        railfw.run_study(cfg)
    assert info.value.key == "track.positions"


def test_layout_keys_need_their_layout_and_missing_file(tmp_path):
    with pytest.raises(ConfigError) as info:
        _run("track.positions=[-0.3,0.3]")
    assert info.value.key == "track.positions"
    with pytest.raises(ConfigError) as info:
        _run("track.layout=file")
    assert info.value.key == "track.layout_file"
    with pytest.raises(ConfigError, match="no such file") as info:
        _run("track.layout=file", f"track.layout_file={tmp_path / 'none.csv'}")
    with pytest.raises(ConfigError, match="must be one of") as info:
        _run("track.layout=surveyed")
    assert info.value.key == "track.layout"
    with pytest.raises(ConfigError, match="continuous foundation is uniform"):
        _run("track.layout=explicit", "track.positions=[-0.3,0.3]", "track.support=continuous")


def test_random_keys_are_refused_outside_the_random_study():
    with pytest.raises(ConfigError, match="study=random_track") as info:
        _run("track.random.spacing=[0.3,0.9]")
    assert info.value.key == "track.random.spacing"


def test_other_studies_on_irregular_layouts():
    z = support_positions(40, 0.6, "midspan") + 0.05 * np.sin(np.arange(40))
    layout = ("track.layout=explicit", f"track.positions={_list(z)}")
    loaded = _run(*layout, "vehicle=single_75kN")  # the loaded track on an irregular layout
    np.testing.assert_allclose(loaded["support_position"].values[1:-1], z, rtol=0, atol=0)  # + 2 mean-track supports
    assert loaded.sizes["support"] == 42 and np.all(np.isfinite(loaded["receptance"].values))
    assert loaded["pad_stiffness"].values.max() > 2 * loaded["pad_stiffness"].values.min()
    both = railfw.run_study(railfw.compose(["study=excitation_comparison", *FAST, *layout]))
    assert both.sizes["excitation"] == 2
    with pytest.raises(ConfigError) as info:
        railfw.run_study(railfw.compose(["study=preload", "vehicle=single_75kN", *layout]))
    assert info.value.key == "track.layout"
    for study in ("preload", "dispersion"):
        with pytest.raises(ConfigError, match="study=random_track") as info:
            railfw.run_study(railfw.compose([f"study={study}", "vehicle=single_75kN", "frequency.num=5",
                                             "track.random.ballast_factor=[0.5,1.5]"]))
        assert info.value.key == "track.random.ballast_factor"
