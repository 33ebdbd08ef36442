"""``railfw-table tab4_3`` ... ``tab4_6``: Tables 4.3-4.6 from a preload run, railfw beside the thesis."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import railfw
from railfw.app import tables4
from railfw.app.tables4 import THESIS_TABLES_4, format_table, table_cells
from railfw.results.netcdf import save_result

ROOT = Path(railfw.__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def tab4_4(tmp_path_factory) -> Path:
    ds = railfw.run_study(railfw.compose(["+experiment=thesis/tab4_4"]))
    return save_result(ds, tmp_path_factory.mktemp("tab4_4") / "result.nc")


def _rows(text: str) -> list[list[str]]:
    return [ln.split() for ln in text.splitlines() if ln[:1].isdigit()]


def test_printed_table_holds_the_run_and_the_thesis(tab4_4, capsys):
    assert tables4.main(["tab4_4", "--result", str(tab4_4)]) == 0
    text = capsys.readouterr().out
    assert text.startswith("Thesis Table 4.4: pad and ballast preloads under one 125 kN wheel (kN)")
    rows = _rows(text)
    assert len(rows) == 12  # supports 0-5 above a sleeper, 1-6 at mid-span
    first = rows[0]  # support 0 above a sleeper: soft pad "ours [thesis]", soft ballast, ...
    assert first[0] == "0" and first[2] == "[63.01]" and first[12] == "[52.64]"
    ds = railfw.open_result(tab4_4)
    ours = float(ds["pad_preload"].sel(ballast_class="soft", excitation="sleeper", support=0)) / 1e3
    assert float(first[1]) == pytest.approx(ours, abs=0.005)
    assert abs(ours - 63.01) < 0.7  # docs/theory/preload.md section 6: within 0.72 kN
    mid = rows[6]
    assert mid[0] == "1" and mid[2] == "[58.07]"
    # the ballast preload is the pad preload less F_c - W_s = 18.5 kN in every cell
    assert float(first[1]) - float(first[3]) == pytest.approx(18.5, abs=0.011)
    assert "railfw's run: L = 4.0 m beyond the wheel, method exact, E I = 6.4e+06 N m^2" in text


def test_differences_match_the_documented_bounds(tab4_4):
    ds = railfw.open_result(tab4_4)
    cells = table_cells("tab4_4", ds)
    pad = [abs(a - b) for (_, var, _, _), (a, b) in cells.items() if var == "pad_preload"]
    assert len(pad) == 36 and 0.3 < max(pad) < 0.72
    text = format_table("tab4_4", cells, ds)
    assert f"pad: largest |railfw - thesis| {max(pad):.2f} kN" in text


def test_stiffness_table_and_the_corrected_entry():
    ds = railfw.run_study(railfw.compose(["+experiment=thesis/tab4_5"]))
    cells = table_cells("tab4_5", ds)
    errors = [abs(a / b - 1) for (a, b) in cells.values()]
    assert 0.02 < max(errors) < 0.0375  # 3.7 % (docs/theory/preload.md section 6)
    assert np.median(errors) < 0.01
    text = format_table("tab4_3", table_cells("tab4_3", None))
    assert "Corrected: the thesis prints 9.38 kN for the stiff ballast preload above a sleeper, support 2" in text
    assert THESIS_TABLES_4[(75e3, "sleeper")]["ballast_preload"]["stiff"][2] == 9.04


def test_wrong_run_is_refused(tab4_4, capsys):
    assert tables4.main(["tab4_3", "--result", str(tab4_4)]) == 2
    err = capsys.readouterr().err
    assert "wheel loads [125000.0] N: Table 4.3 needs one wheel of 75 kN" in err


def test_from_mlflow_runs(tmp_path):
    """The real CLI: a tracked tab4_3 run in an embedded sqlite store, then railfw-table reads it back."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           "RAILFW_RUNS_DIR": str(tmp_path / "runs")}
    env.pop("MLFLOW_TRACKING_URI", None)
    run = subprocess.run([sys.executable, "-m", "railfw", "+experiment=thesis/tab4_3"], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=300, check=False)
    assert run.returncode == 0, run.stderr[-2000:]
    table = subprocess.run([sys.executable, "-m", "railfw.app.tables4", "tab4_3"], cwd=tmp_path, env=env,
                           capture_output=True, text=True, timeout=300, check=False)
    assert table.returncode == 0, table.stderr[-2000:]
    assert "-- MLflow run " in table.stdout.splitlines()[0]
    assert _rows(table.stdout)[0][:3] == ["0", "43.30", "[43.84]"]
    missing = subprocess.run([sys.executable, "-m", "railfw.app.tables4", "tab4_4"], cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=300, check=False)
    assert missing.returncode == 1
    expected = "no finished preload run under 125 kN in experiment 'thesis/tab4_4' or 'preload' or 'railfw'"
    assert expected in missing.stderr


def test_tab8_2_goes_to_its_printer(tmp_path, capsys):
    """``railfw-table tab8_2 <experiment>`` is railfw.app.table8_2's command (an empty store: no runs)."""
    assert tables4.main(["tab8_2", "thesis/tab8_2", "--runs-dir", str(tmp_path)]) == 1
    assert "no finished runs in experiment 'thesis/tab8_2'" in capsys.readouterr().err
