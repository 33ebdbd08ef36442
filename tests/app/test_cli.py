"""End to end through the command line: runs/, NetCDF, PNG, MLflow (sqlite and server), sweeps,
one-line errors, interrupts, concurrent first use of a fresh store."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest
from mlflow_server import mlflow_server

FAST = ["frequency.num=60", "track.num_supports=160"]
#: a run that computes for a minute or more (to be interrupted), far longer than a fresh MLflow store takes
#: to open its run (several seconds): the interrupt must land while the loky workers compute
LONG = ["frequency.num=1000000", "track.num_supports=2000", "solver.far_field=free", "study.tdr=false"]


def _railfw(args, runs_dir: Path, cwd: Path, env_extra=None, check=True):
    env = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir), **(env_extra or {})}
    env.pop("MLFLOW_TRACKING_URI", None) if "MLFLOW_TRACKING_URI" not in (env_extra or {}) else None
    proc = subprocess.run([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, capture_output=True, check=False,
                          text=True, timeout=300)
    if check and proc.returncode != 0:
        raise AssertionError(f"railfw {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    return proc


def _runs(uri: str):
    import mlflow

    mlflow.set_tracking_uri(uri)
    return mlflow.search_runs(experiment_names=["receptance"], output_format="list")  # tracking.experiment: auto


def _sqlite(runs_dir: Path) -> str:
    return f"sqlite:///{runs_dir / 'mlflow.db'}"


@pytest.mark.slow
def test_default_run_writes_result_plot_and_mlflow_run(tmp_path, runs_dir):
    _railfw(FAST, runs_dir, tmp_path)
    from matplotlib.image import imread

    results = list(runs_dir.glob("*/*/result.nc"))
    assert len(results) == 1 and imread(results[0].parent / "result.png").shape[:2] == (870, 800)
    [run] = _runs(_sqlite(runs_dir))
    assert run.info.status == "FINISHED"
    assert run.data.params["track.pad.stiffness"] == "68800000.0"
    assert 120 < run.data.metrics["first_peak_frequency_hz"] < 140  # MLflow names carry units
    from mlflow.tracking import MlflowClient

    names = {a.path for a in MlflowClient(_sqlite(runs_dir)).list_artifacts(run.info.run_id)}
    assert {"result.nc", "result.png", "config.yaml"} <= names


@pytest.mark.slow
def test_joblib_sweep_on_fresh_and_existing_store(tmp_path, runs_dir):
    sweep = ["-m", "track.pad.stiffness=68.8e6,344e6", "study.excitation=midspan,sleeper",
             "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", *FAST]
    for round_ in (1, 2):
        _railfw(sweep, runs_dir, tmp_path)
        runs = _runs(_sqlite(runs_dir))
        parents = [r for r in runs if r.info.run_name == "sweep"]
        children = [r for r in runs if "mlflow.parentRunId" in r.data.tags]
        assert len(parents) == round_ and len(children) == 4 * round_
        assert all(r.info.status == "FINISHED" for r in runs)
        newest = max(parents, key=lambda r: r.info.start_time)
        mine = [c for c in children if c.data.tags["mlflow.parentRunId"] == newest.info.run_id]
        assert sorted(c.data.params["study.excitation"] for c in mine) == ["midspan", "midspan", "sleeper", "sleeper"]
    assert len(list(runs_dir.glob("multirun/*/*/*/result.nc"))) == 8


@pytest.mark.slow
def test_bad_input_is_refused_before_tracking_and_keeps_earlier_results(tmp_path, runs_dir):
    bad = [*FAST, "track.spacing=600"]
    proc = _railfw(bad, runs_dir, tmp_path, check=False)
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        "railfw: error: track.spacing=600.0: outside the plausible range (between 0.2 and 2 m); values are SI units"]
    assert not runs_dir.exists() or not any(runs_dir.iterdir())  # no store, no run folder with only Hydra files
    _railfw(FAST, runs_dir, tmp_path)
    assert _railfw(bad, runs_dir, tmp_path, check=False).returncode == 2
    assert [r.info.status for r in _runs(_sqlite(runs_dir))] == ["FINISHED"]  # no FAILED run for bad input
    assert len(list(runs_dir.glob("*/*/result.nc"))) == len(list(runs_dir.glob("*/*/.hydra"))) == 1


@pytest.mark.parametrize(("override", "message"), [
    ("~frequency", "railfw: error: frequency=null: missing"),
    ("~rail", "railfw: error: rail=null: missing"),
    ("~track", "railfw: error: track=null: missing"),
    ("rail.E=${oc.env:RAILFW_TEST_NOPE}",
     "railfw: error: rail.E='${oc.env:RAILFW_TEST_NOPE}': cannot be resolved: "
     "\"Environment variable 'RAILFW_TEST_NOPE' not found"),
    ("rail.E=${rail.E}", "railfw: error: rail.E='${rail.E}': cannot be resolved: Recursive interpolation detected"),
    ("+experiment=../../x", "railfw: error: experiment='../../x': refused"),
    # Hydra's own composition errors (raised inside hydra.main) are checked before it runs
    ("track.pad.stifness=1e8", "railfw: error: track.pad.stifness=100000000.0: unknown key, read by no track "
                               "builder or support law 'pad_sleeper_ballast'; did you mean track.pad.stiffness?"),
    # a key that adding with "+" would not make valid: why it is refused, and no "use +key" advice
    ("track.support_spacing=600", "railfw: error: track.support_spacing=600: unknown key, read by no track builder "
                                  "or support law 'pad_sleeper_ballast'; did you mean track.spacing? (a typo"),
    ("rail.name=nosuchrail", "railfw: error: rail.name='nosuchrail': unknown key, read by no rail model 'timoshenko'; "
                             "did you mean rail.model?"),
    # a key the track builder reads that no preset has: how to add it
    ("track.preload.pad_table.loads=[1e3,2e3]", "railfw: error: track.preload.pad_table.loads='[1000.0,2000.0]': "
                                                "unknown key (to add a key that no preset has, use "
                                                "+track.preload.pad_table.loads=...)"),
    ("rail=nonexistent", "railfw: error: rail='nonexistent': no such config option; available: ch4_timoshenko"),
    ("+experiment=thesis/nope", "railfw: error: experiment='thesis/nope': no such config option"),
])
def test_config_errors_are_one_line_with_status_2(tmp_path, runs_dir, override, message):
    proc = _railfw(["frequency.num=30", override], runs_dir, tmp_path, check=False)
    assert proc.returncode == 2, proc.stderr
    [line] = proc.stderr.splitlines()
    assert line.startswith(message), line
    assert message.split(": ", 2)[-1] not in proc.stdout  # not logged a second time
    assert not runs_dir.exists() or not any(runs_dir.iterdir())


def test_help_says_what_railfw_is_and_lists_the_thesis_presets(tmp_path, runs_dir):
    proc = _railfw(["--help"], runs_dir, tmp_path)
    assert proc.stdout.startswith("railfw: railway track vibration")
    assert "railfw +experiment=thesis/fig2_12" in proc.stdout  # how to use a preset of the group listed
    assert re.search(r"^experiment/thesis: .*\bfig2_12\b", proc.stdout, flags=re.M)
    assert "railfw-plugins" in proc.stdout and not (runs_dir.exists() and any(runs_dir.iterdir()))


def test_a_closed_stdout_ends_the_command_without_a_traceback(tmp_path):
    script = ("import sys, railfw.app.cli as cli\n"
              "def main():\n    raise BrokenPipeError(32, 'Broken pipe')\n"
              "cli.main = main\ncli.console_main()\n")
    proc = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                          check=False)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr


def test_callback_overrides_are_refused_before_hydra_runs(tmp_path, runs_dir):
    target = tmp_path / "copied"
    proc = _railfw(["+hydra.callbacks.x._target_=shutil.copyfile", f"+hydra.callbacks.x.src={__file__}",
                    f"+hydra.callbacks.x.dst={target}"], runs_dir, tmp_path, check=False)
    assert proc.returncode == 2 and proc.stderr.startswith("railfw: error: hydra.callbacks.x._target_=")
    assert not target.exists() and not runs_dir.exists()


@pytest.mark.slow
def test_sweep_with_a_failing_job_marks_it_and_exits_non_zero(tmp_path, runs_dir):
    proc = _railfw(["-m", "track.spacing=0.6,600", *FAST], runs_dir, tmp_path, check=False)
    assert proc.returncode == 1
    runs = _runs(_sqlite(runs_dir))
    [parent] = [r for r in runs if r.info.run_name == "sweep"]
    assert parent.info.status == "FAILED" and "track.spacing=600" in parent.data.tags["railfw.error"]
    status = {r.data.params["track.spacing"]: r.info.status for r in runs if r is not parent}
    assert status == {"0.6": "FINISHED"}  # the bad job was refused before it could open a run
    assert re.search(r"1 sweep job\(s\) failed: [^;]*track\.spacing=600[^;]*: track\.spacing=600\.0", proc.stderr)


@pytest.mark.slow
def test_sweep_failures_are_counted_without_tracking(tmp_path, runs_dir):
    proc = _railfw(["-m", "tracking.enabled=false", "track.num_supports=160,20", "frequency.num=30", "n_jobs=1",
                    "solver.far_field=free"],
                   runs_dir, tmp_path, check=False)
    assert proc.returncode == 1
    [line] = [x for x in proc.stderr.splitlines() if x.startswith("railfw: error:")]
    assert "1 sweep job(s) failed" in line and "track.num_supports=20: too few supports" in line
    assert not (runs_dir / "mlflow.db").exists()
    assert len(list(runs_dir.glob("multirun/*/*/*/result.nc"))) == 1


def _start(args, runs_dir: Path, cwd: Path) -> subprocess.Popen:
    env = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir)}
    env.pop("MLFLOW_TRACKING_URI", None)
    return subprocess.Popen([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _wait_for(proc: subprocess.Popen, text: str, count: int = 1) -> None:
    """Read the child's stdout (Hydra's log) until ``text`` has appeared ``count`` times."""
    seen = 0
    for line in proc.stdout:
        seen += text in line
        if seen >= count:
            return
    raise AssertionError(f"{text!r} never appeared; stderr:\n{proc.stderr.read()[-3000:]}")


def _loky_workers(parent: int) -> list[int]:
    from railfw.app.reaper import marked_processes

    return [pid for pid in marked_processes(parent) if b"loky" in Path(f"/proc/{pid}/cmdline").read_bytes()]


def _computing_workers(proc: subprocess.Popen, timeout: float = 60.0) -> list[int]:
    """The loky workers of the still-running ``proc`` once they have started (polled, not a fixed sleep)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, "the run ended before it could be interrupted"
        if workers := _loky_workers(proc.pid):
            time.sleep(0.5)  # let them take their first chunks
            return workers
        time.sleep(0.1)
    raise AssertionError(f"no loky workers within {timeout:g} s")


@pytest.mark.slow
def test_ctrl_c_ends_the_run_killed_with_one_line_and_status_130(tmp_path, runs_dir):
    proc = _start(LONG, runs_dir, tmp_path)
    _wait_for(proc, "MLflow run")
    workers = _computing_workers(proc)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert stderr.splitlines() == ["railfw: interrupted"]
    [run] = _runs(_sqlite(runs_dir))
    assert run.info.status == "KILLED" and run.data.tags["railfw.error"] == "interrupted"
    assert workers and not _survivors(workers)


def _survivors(pids: list[int], wait_s: float = 10.0) -> list[int]:
    """Those of ``pids`` still running after up to ``wait_s`` (the watchdog ends them within ~1 s)."""
    deadline = time.monotonic() + wait_s
    while (alive := [pid for pid in pids if Path(f"/proc/{pid}").exists()]) and time.monotonic() < deadline:
        time.sleep(0.2)
    return alive


@pytest.mark.slow
def test_ctrl_c_in_a_sweep_ends_parent_and_job_killed(tmp_path, runs_dir):
    proc = _start(["-m", "study.excitation=midspan,sleeper", "n_jobs=1", *LONG], runs_dir, tmp_path)
    _wait_for(proc, "MLflow run")  # the job's (the sweep's own run is not logged)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130 and stderr.splitlines() == ["railfw: interrupted"]
    runs = _runs(_sqlite(runs_dir))
    [parent] = [r for r in runs if r.info.run_name == "sweep"]
    [job] = [r for r in runs if r is not parent]  # the second job never started
    assert parent.info.status == job.info.status == "KILLED"
    assert job.data.params["study.excitation"] == "midspan"


@pytest.mark.slow
def test_killed_run_is_marked_at_the_next_start_and_leaves_no_workers(tmp_path, runs_dir):
    proc = _start(LONG, runs_dir, tmp_path)
    _wait_for(proc, "MLflow run")
    workers = _computing_workers(proc)
    proc.kill()
    proc.communicate(timeout=60)
    assert workers and not _survivors(workers)
    [stale] = _runs(_sqlite(runs_dir))
    assert stale.info.status == "RUNNING"
    _railfw([*FAST, "study.tdr=false", "n_jobs=1"], runs_dir, tmp_path)
    runs = {r.info.run_id: r for r in _runs(_sqlite(runs_dir))}
    assert runs[stale.info.run_id].info.status == "KILLED"
    assert f"process {proc.pid} on" in runs[stale.info.run_id].data.tags["railfw.stale"]
    assert sorted(r.info.status for r in runs.values()) == ["FINISHED", "KILLED"]


@pytest.mark.slow
def test_concurrent_first_runs_share_a_fresh_store(tmp_path):
    for trial in range(2):
        runs_dir = tmp_path / f"runs{trial}"
        procs = [_start(["frequency.num=20", "track.num_supports=160", "study.tdr=false", "n_jobs=1"], runs_dir,
                        tmp_path) for _ in range(3)]
        outputs = [p.communicate(timeout=300) for p in procs]
        assert [p.returncode for p in procs] == [0, 0, 0], [err[-2000:] for _, err in outputs]
        runs = _runs(_sqlite(runs_dir))
        assert len(runs) == 3 and all(r.info.status == "FINISHED" for r in runs)


@pytest.mark.slow
def test_two_joblib_sweeps_at_once_on_a_fresh_store_keep_both_parents(tmp_path, runs_dir):
    sweep = ["-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "study.excitation=midspan,sleeper",
             "frequency.num=20", "track.num_supports=160", "study.tdr=false"]
    procs = [_start(sweep, runs_dir, tmp_path) for _ in range(2)]
    errors = [p.communicate(timeout=300)[1] for p in procs]
    assert [p.returncode for p in procs] == [0, 0], errors
    runs = _runs(_sqlite(runs_dir))
    parents = {r.info.run_id for r in runs if r.info.run_name == "sweep"}
    children = [r for r in runs if r.info.run_name != "sweep"]
    assert len(parents) == 2 and len(children) == 4 and all(r.info.status == "FINISHED" for r in runs)
    per_parent = Counter(r.data.tags["mlflow.parentRunId"] for r in children)
    assert per_parent == dict.fromkeys(parents, 2)


@pytest.mark.slow
def test_tracking_server_by_configuration(tmp_path, runs_dir):
    with mlflow_server(tmp_path / "server") as port:
        uri = f"http://127.0.0.1:{port}"
        _railfw([*FAST, f"tracking.uri={uri}"], runs_dir, tmp_path)
        _railfw([*FAST, "study.excitation=sleeper"], runs_dir, tmp_path, env_extra={"MLFLOW_TRACKING_URI": uri})
        runs = _runs(uri)
        assert len(runs) == 2 and all(r.info.status == "FINISHED" for r in runs)
        assert not (runs_dir / "mlflow.db").exists()  # nothing went to the embedded store


def test_plugin_listing_shows_every_group():
    out = subprocess.run([sys.executable, "-c", "from railfw.app.cli import list_plugins_main; list_plugins_main()"],
                         capture_output=True, text=True, check=True).stdout
    headers = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(railfw\.\w+) \((\d+)\)$", out, re.M)}
    assert set(headers) == {"railfw.rails", "railfw.supports", "railfw.wheels", "railfw.radiation",
                            "railfw.roughness", "railfw.dampers", "railfw.studies"}
    names = set(re.findall(r"^  (\w+) ", out, re.M))  # first column of each plugin row, whole names
    assert {"timoshenko", "double_timoshenko", "multi_beam", "pad_sleeper_ballast", "receptance", "dispersion",
            "excitation_comparison"} <= names
    assert sum(headers.values()) == len(re.findall(r"^  \w+ ", out, re.M))


def test_sweep_with_a_bad_key_opens_no_sweep_run(tmp_path, runs_dir):
    """A typo in a sweep is refused before Hydra starts it: no parent run is left RUNNING."""
    proc = _railfw(["-m", "track.pad.stifness=1e8,2e8", "frequency.num=10"], runs_dir, tmp_path, check=False)
    assert proc.returncode == 2
    [line] = proc.stderr.splitlines()
    assert line.startswith("railfw: error: track.pad.stifness=") and "did you mean track.pad.stiffness?" in line
    assert not runs_dir.exists() or not any(runs_dir.rglob("mlflow.db"))


def test_results_are_imported_without_pyarrow_which_stays_importable():
    code = (
        "import importlib.util, sys\n"
        "from railfw.app.startup import import_results\n"
        "import_results()\n"
        "assert 'xarray' in sys.modules and 'pandas' in sys.modules\n"
        "assert 'pyarrow' not in sys.modules, 'pandas imported pyarrow'\n"
        "if importlib.util.find_spec('pyarrow') is not None:\n"
        "    import pyarrow\n"
        "    assert pyarrow.__version__\n"
        "print('ok')\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=120)
    assert proc.returncode == 0 and proc.stdout.strip() == "ok", proc.stderr[-2000:]


# --- issue 20: trust boundary and bad command-line input ---------------------------------------------------------

def _refused_in_one_line(proc, start: str) -> str:
    assert proc.returncode == 2, proc.stderr[-3000:]
    [line] = proc.stderr.splitlines()
    assert line.startswith(start), line
    return line


def _outside_callback(folder: Path, target: Path, kind: str) -> Path:
    """A config file outside conf/ whose node, placed in hydra.callbacks, would write ``target``."""
    folder.mkdir(parents=True, exist_ok=True)
    node = {"copy": f"{{_target_: shutil.copyfile, src: {__file__}, dst: {target}}}",
            "log": f"{{_target_: logging.FileHandler, filename: {target}}}"}[kind]
    (folder / "evil_cb.yaml").write_text(f"# MARKER-outside-file\npwn: {node}\n")
    return folder / "evil_cb"


@pytest.mark.parametrize("kind", ["copy", "log"])
@pytest.mark.parametrize("package", ["hydra.callbacks", "a.b", "_global_.hydra.callbacks"])
def test_package_overrides_cannot_load_an_outside_callback(tmp_path, runs_dir, kind, package):
    target = tmp_path / "written"
    config = _outside_callback(tmp_path / "outside", target, kind)
    up = "../" * (len(Path(__file__).resolve().parents) + 8)
    proc = _railfw(["frequency.num=10", f"+experiment@{package}={up}{str(config).lstrip('/')}"], runs_dir, tmp_path,
                   check=False)
    line = _refused_in_one_line(proc, f"railfw: error: experiment@{package}=")
    assert "refused" in line and "MARKER" not in proc.stderr + proc.stdout  # not loaded, not quoted
    assert not target.exists() and not runs_dir.exists()


def test_a_trusted_preset_cannot_be_placed_into_hydra(tmp_path, runs_dir):
    proc = _railfw(["frequency.num=10", "+rail@hydra.callbacks.y=ch5_timoshenko"], runs_dir, tmp_path, check=False)
    assert "refused" in _refused_in_one_line(proc, "railfw: error: rail@hydra.callbacks.y=")
    assert not runs_dir.exists()


def test_hydra_logging_overrides_cannot_open_files_or_run_code(tmp_path, runs_dir):
    victim = tmp_path / "notes.txt"
    victim.write_text("keep me\n")
    proc = _railfw(["frequency.num=10",
                    f"+hydra.job_logging.handlers.x={{class:logging.FileHandler,filename:{victim},mode:w}}"],
                   runs_dir, tmp_path, check=False)
    assert "refused" in _refused_in_one_line(proc, "railfw: error: hydra.job_logging.handlers.x=")
    assert victim.read_text() == "keep me\n"
    touched = tmp_path / "touched"
    proc = _railfw(["frequency.num=10", f"+hydra.hydra_logging.handlers.x={{class:subprocess.Popen,args:[touch,"
                                        f"{touched}]}}"], runs_dir, tmp_path, check=False)
    assert "refused" in _refused_in_one_line(proc, "railfw: error: hydra.hydra_logging.handlers.x=")
    assert not touched.exists() and not runs_dir.exists()


def test_flags_that_read_outside_configs_or_pickles_are_refused(tmp_path, runs_dir):
    import pickle

    target = tmp_path / "written"
    outside = tmp_path / "outside"
    (outside / "rail").mkdir(parents=True)
    (outside / "rail" / "pwn.yaml").write_text(
        f"# @package _global_\nhydra:\n  callbacks:\n    pwn: {{_target_: shutil.copyfile, src: {__file__}, "
        f"dst: {target}}}\n")
    for flags in (["--config-dir", str(outside)], [f"-cd={outside}"], ["--config-d", str(outside)]):
        proc = _railfw([*flags, "rail=pwn", "frequency.num=10"], runs_dir, tmp_path, check=False)
        assert "refused: Hydra's --config-dir" in _refused_in_one_line(proc, "railfw: error: -")
    made = tmp_path / "unpickled"

    class Evil:
        def __reduce__(self):
            return os.mkdir, (str(made),)

    rerun = tmp_path / "config.pickle"
    rerun.write_bytes(pickle.dumps(Evil()))
    proc = _railfw(["--experimental-rerun", str(rerun)], runs_dir, tmp_path, check=False)
    assert "unpickles a file" in _refused_in_one_line(proc, f"railfw: error: --experimental-rerun='{rerun}'")
    assert not target.exists() and not made.exists() and not runs_dir.exists()


@pytest.mark.parametrize(("override", "start"), [
    ("vehicle=null", "railfw: error: vehicle=null: vehicle is a config group: its value names one of its options: "
                     "none, "),
    ("study=null", "railfw: error: study=null: study is a config group"),
    ("rail=null", "railfw: error: rail=null: rail is a config group"),
    ("track=null", "railfw: error: track=null: track is a config group"),
    ("tracking=null", "railfw: error: tracking=null: tracking is a config group"),
    ("rail=5", "railfw: error: rail=5: rail is a config group"),
    ("rail=[5]", "railfw: error: rail=[5]: rail is a config group"),
    ("seed=" + "9" * 400, "railfw: error: seed=999"),
    ("study.bands=[50," + "9" * 400 + "]", "railfw: error: study.bands=999"),
])
def test_a_group_without_a_name_or_a_huge_integer_is_one_line_before_tracking(tmp_path, runs_dir, override, start):
    line = _refused_in_one_line(_railfw(["frequency.num=10", override], runs_dir, tmp_path, check=False), start)
    assert len(line) < 400 and "Traceback" not in line
    assert not runs_dir.exists()


def test_a_file_header_and_a_huge_value_are_quoted_short(tmp_path, runs_dir):
    secret = tmp_path / "secret.txt"
    secret.write_text("root:x:0:0:root:/root:/bin/bash" + ":SECRET" * 5000 + "\x1b[2J\nx\n")
    proc = _railfw(["frequency.num=10", "track.layout=file", f"track.layout_file={secret}"], runs_dir, tmp_path,
                   check=False)
    line = _refused_in_one_line(proc, "railfw: error: track.layout_file=")
    assert line.count("SECRET") * len(":SECRET") < 80 and "\x1b" not in line and len(line) < 700
    proc = _railfw(["frequency.num=10", "study.name=" + "x" * 100_000], runs_dir, tmp_path, check=False)
    line = _refused_in_one_line(proc, "railfw: error: study.name=")
    assert len(line) < 700 and "…" in line
    assert not runs_dir.exists() or not any(runs_dir.iterdir())


@pytest.mark.slow
def test_a_whole_plugin_node_on_the_command_line_replaces_it(tmp_path, runs_dir):
    table = tmp_path / "wheel.csv"
    table.write_text("wavelength_m,level_db\n0.001,-10\n0.01,-5\n0.1,0\n1.0,5\n")
    args = ["study=train_noise", "solver.far_field=free", f"study.roughness.wheel={{model: tabulated, file: {table}}}",
            "study.roughness.rail={model: iso3095_limit, offset: 3}",  # its own model: merged, a new key added
            "frequency.start=400", "frequency.stop=1200", "frequency.num=20", "study.bands=[500,1000]",
            "track.num_supports=100", "tracking.enabled=false"]
    proc = _railfw(args, runs_dir, tmp_path)
    [result] = runs_dir.glob("*/*/result.nc")
    config = (result.parent / ".hydra" / "config.yaml").read_text()
    assert "brake" not in config and f"file: {table}" in config and "offset: 3" in config, proc.stderr
