"""The forked plot worker of the command line: same plot as in-process, errors reported, quick to end."""

from __future__ import annotations

import time

import numpy as np
import pytest

import railfw
from railfw.app.plot_worker import PlotError, PlotWorker
from railfw.results.netcdf import save_result


@pytest.fixture(scope="module")
def result():
    return railfw.run_study(railfw.compose(["n_jobs=1", "frequency.num=40", "study.tdr=false"]))


def test_the_worker_draws_the_plot_of_the_result_as_saved(result, tmp_path):
    """The worker plots the Dataset it is handed while the caller saves it: the same picture as the
    in-process plot of the file read back."""
    import matplotlib.image

    from railfw.results.netcdf import open_result
    from railfw.results.plots import plot_result

    worker = PlotWorker.start()
    worker.submit(result, tmp_path / "worker.png")
    saved = save_result(result, tmp_path / "result.nc")
    by_worker = worker.wait()
    from_file = plot_result(open_result(saved), tmp_path / "here.png")
    a, b = matplotlib.image.imread(by_worker), matplotlib.image.imread(from_file)
    assert a.shape == b.shape and np.array_equal(a, b)
    assert worker.pid == 0  # reaped


def test_a_failed_plot_is_reported(result, tmp_path):
    worker = PlotWorker.start()
    with pytest.raises(PlotError, match="FileNotFoundError|OSError"):
        worker.plot(result, tmp_path / "no such directory" / "x.png")


def test_an_aborted_plot_ends_the_worker_at_once(result, tmp_path):
    worker = PlotWorker.start()
    worker.submit(result, tmp_path / "x.png")
    start = time.perf_counter()
    worker.abort()
    assert time.perf_counter() - start < 0.5 and worker.pid == 0


def test_an_unused_worker_ends_at_once():
    worker = PlotWorker.start()
    start = time.perf_counter()
    worker.close()
    assert time.perf_counter() - start < 0.5 and worker.pid == 0
