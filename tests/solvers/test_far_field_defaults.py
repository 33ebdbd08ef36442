"""Far-field defaults: periodic for the general presets, free (the thesis's finite layout) for the thesis presets."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import railfw

THESIS = sorted(p.stem for p in (Path(__file__).parents[2] / "conf" / "experiment" / "thesis").glob("*.yaml"))


def test_default_far_field_is_periodic():
    cfg = railfw.compose([])
    assert cfg["solver"]["far_field"] == "periodic" and cfg["solver"]["name"] == "auto"


@pytest.mark.parametrize("preset", THESIS)
def test_thesis_presets_with_a_discrete_track_keep_the_free_far_field(preset):
    cfg = railfw.compose([f"+experiment=thesis/{preset}"])
    static = cfg["study"]["name"] in ("dispersion", "preload")  # static studies: no solver
    if cfg["track"]["support"] == "discrete" and not static:
        assert cfg["solver"]["far_field"] == "free", preset


def test_periodic_default_needs_no_coverage_margin():
    """20 supports cannot cover the EN 15461 positions with a free far field; the periodic default runs."""
    overrides = ["track.num_supports=20", "frequency.num=8", "n_jobs=1"]
    ds = railfw.run_study(railfw.compose(overrides))
    assert ds.attrs["far_field"] == "periodic" and np.all(np.isfinite(ds.tdr_narrowband))
    from railfw.errors import ConfigError

    with pytest.raises(ConfigError, match="too few supports"):
        railfw.run_study(railfw.compose([*overrides, "solver.far_field=free"]))


def test_dense_solver_asks_for_the_free_far_field():
    from railfw.errors import ConfigError

    with pytest.raises(ConfigError, match="solver.far_field=free"):
        railfw.run_study(railfw.compose(["solver.name=dense", "frequency.num=4", "n_jobs=1"]))
