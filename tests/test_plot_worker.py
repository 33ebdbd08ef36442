"""The forked plot worker of the command line: same plot as in-process, quick to end when unused."""

from __future__ import annotations

import time

import numpy as np
import pytest

import railfw
from railfw.plot_worker import PlotError, PlotWorker
from railfw.results import save_result


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    ds = railfw.run_study(railfw.compose(["n_jobs=1", "frequency.num=40", "study.tdr=false"]))
    return ds, save_result(ds, tmp_path_factory.mktemp("plot") / "result.nc")


def test_the_worker_writes_the_plot_of_the_saved_result(saved, tmp_path):
    import matplotlib.image

    from railfw.plotting import plot_result

    ds, path = saved
    worker = PlotWorker.start()
    by_worker = worker.plot(path, tmp_path / "worker.png")
    in_process = plot_result(ds, tmp_path / "here.png")
    a, b = matplotlib.image.imread(by_worker), matplotlib.image.imread(in_process)
    assert a.shape == b.shape and np.array_equal(a, b)


def test_a_failed_plot_is_reported(tmp_path):
    worker = PlotWorker.start()
    with pytest.raises(PlotError, match="ResultFileError|FileNotFoundError|OSError"):
        worker.plot(tmp_path / "missing.nc", tmp_path / "x.png")


def test_an_unused_worker_ends_at_once():
    worker = PlotWorker.start()
    start = time.perf_counter()
    worker.close()
    assert time.perf_counter() - start < 0.5 and worker.pid == 0
