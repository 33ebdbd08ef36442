"""Trust boundary: overrides that would run code or read configs outside conf/ are refused."""

from __future__ import annotations

import pytest

import railfw
from railfw.config.overrides import screen_overrides
from railfw.errors import ConfigError


@pytest.mark.parametrize("override", [
    "+hydra.callbacks.x._target_=shutil.copyfile",
    "hydra.callbacks.mlflow_sweep._target_=os.system",
    "~hydra.callbacks.mlflow_sweep",
    "++hydra={callbacks:{x:{_target_:os.system}}}",
    "hydra.searchpath=[file:///tmp]",
    "+thing._target_=os.system",
    "hydra.launcher._target_=os.system",
    "+experiment=../../x",
    "experiment=/etc/passwd",
    "+experiment=thesis/ch6_discrete,../../x",
    "hydra/launcher=../../evil",
    "rail=..\\..\\x",
    "=x", "+=config",  # no key: Hydra's root group
])
def test_refused(override):
    with pytest.raises(ConfigError, match="refused"):
        screen_overrides(["frequency.num=20", override])


@pytest.mark.parametrize("override", [
    "+experiment=thesis/ch6_discrete", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "track.spacing=0.6",
    "~frequency", "paths.runs_dir=../elsewhere", "rail.E=${oc.env:E,2.1e11}", "-m", "--cfg", "job",
    "study.excitation=midspan,sleeper",
])
def test_allowed(override):
    screen_overrides([override])


def test_compose_refuses_callbacks_and_escaping_experiments(tmp_path):
    with pytest.raises(ConfigError, match=r"hydra\.callbacks"):
        railfw.compose(["+hydra.callbacks.x._target_=shutil.copyfile", f"+hydra.callbacks.x.src={__file__}",
                        f"+hydra.callbacks.x.dst={tmp_path / 'copy'}"])
    with pytest.raises(ConfigError, match="conf/experiment/"):
        railfw.compose(["+experiment=../../x"])
    assert not (tmp_path / "copy").exists()


# --- issue 20: package overrides, Hydra's logging and flags, escapes however spelled ----------------------------

UP = "../" * 12  # from conf/<group>/ past the file system's root


@pytest.mark.parametrize("override", [
    f"+experiment@hydra.callbacks={UP}tmp/evil_cb",  # the reported one: the package skipped the path check
    f"+experiment@a.b={UP}tmp/evil",  # any package: the choice still leaves conf/
    "+rail@hydra.callbacks.y=ch5_timoshenko",  # a trusted file, but into hydra
    "+rail@hydra=ch5_timoshenko",
    "+rail@_global_.hydra.callbacks.y=ch5_timoshenko",
    "+rail@x._global_.hydra.callbacks=ch5_timoshenko",  # Hydra cuts at the last _global_
    "+rail@x_global_.hydra.callbacks=ch5_timoshenko",  # ... even inside a name
    "+rail@_global_=ch5_timoshenko",  # the root: a file's own hydra: node would reach hydra.*
    "+rail@=ch5_timoshenko",  # an empty package is the root too
    "+hydra/job_logging@_group_.handlers=default",  # _group_ is replaced by hydra.job_logging
    "+rail@$x=ch5_timoshenko",
    "hydra/launcher@hydra.launcher=joblib",
])
def test_package_overrides_into_hydra_or_the_root_are_refused(override):
    with pytest.raises(ConfigError, match="refused"):
        screen_overrides([override])


@pytest.mark.parametrize("override", [
    "+experiment=${oc.env:HOME}/evil",  # a group choice's interpolation is resolved, then loaded
    "rail=${oc.env:RAILFW_X}",
    "+experiment='../../x'",  # quoted
    "+experiment=choice(thesis/fig2_12,../../x)",
    "+experiment=glob(../../*)",
    "rail=[ch5_timoshenko,/etc/x]",
    "+experiment=~/x",
    "+experiment=C:/x",
    "+tab8_2/position=../../../../x",
    "~rail=../x",
])
def test_group_choices_leaving_conf_are_refused_however_spelled(override):
    with pytest.raises(ConfigError, match="refused: a config group choice must name a file inside conf/"):
        screen_overrides([override])


@pytest.mark.parametrize("override", [
    "+hydra.job_logging.handlers.x={class:logging.FileHandler,filename:/tmp/x,mode:w}",
    "+hydra.hydra_logging.handlers.x={class:subprocess.Popen,args:[true]}",
    "hydra.job_logging.root.level=DEBUG",
    "~hydra.job_logging",
    "+hydra.job.env_set.LD_PRELOAD=/tmp/evil.so",
    "hydra.job={env_set:{LD_PRELOAD:/tmp/evil.so}}",
    "+hydra.sweeper.params.rail=../../../x",  # its values are overrides of every job
    "hydra.job.name=../../../../x",  # the job log's file name
    "hydra.runtime.output_dir=/tmp",
    "hydra.env={}",
    "hydra.launcher.n_jobs=${oc.decode:'{x:1}'}",  # could build a _target_ node
    "hydra.output_subdir=../../..",
    "hydra.output_subdir=/etc",
    "hydra.output_subdir=${oc.env:HOME}",
    "hydra.launcher=basic",
])
def test_hydra_keys_outside_the_allowed_ones_are_refused(override):
    with pytest.raises(ConfigError, match="refused"):
        screen_overrides([override])


@pytest.mark.parametrize("override", [
    "+rail@rail2=ch5_timoshenko", "track/preload@track=soft_pad,medium_pad", "+track/preload@track=soft_pad",
    "hydra/job_logging=disabled", "hydra/hydra_logging=none", "hydra.launcher.n_jobs=4",
    "hydra.sweeper.max_batch_size=2",
    "hydra.run.dir=elsewhere/${now:%H}", "hydra.sweep.subdir=${hydra.job.num}", "hydra.verbose=true", "hydra.mode=RUN",
    "hydra.output_subdir=null", "hydra.output_subdir=.config", "hydra.job.chdir=true", "seed=${oc.env:SEED,1}",
    "n_jobs=1", "paths={runs_dir:/tmp/x}", "+experiment=thesis/fig2_12,thesis/fig4_14", "rail=glob(ch*)",
    "study.excitation=choice(midspan,sleeper)", "frequency.num=range(10,30,10)", "rail.E=2.1e11",
])
def test_allowed_spellings(override):
    screen_overrides([override])


@pytest.mark.parametrize("argv", [
    ["--config-dir", "/tmp/x", "rail=pwn"], ["--config-dir=/tmp/x"], ["-cd", "/tmp/x"], ["-cd=/tmp/x"], ["-cd/tmp/x"],
    ["--config-d", "/tmp/x"], ["--conf", "/tmp/x"], ["--config-path", "/tmp"], ["-cp", "/tmp"],
    ["--config-name", "../../x"], ["-cn", "x"], ["--experimental-rerun", "/tmp/config.pickle"], ["--exp", "x"],
    ["--c", "x"],
])
def test_flags_that_read_outside_configs_or_pickles_are_refused(argv):
    with pytest.raises(ConfigError, match="refused: Hydra's --(config|experimental)"):
        screen_overrides(argv)


@pytest.mark.parametrize("argv", [
    ["--info"], ["--info", "searchpath"], ["-i", "defaults"], ["--cfg", "job"], ["-c", "hydra"], ["--cfg=all"],
    ["--resolve", "--cfg", "job"], ["--package", "rail", "--cfg", "job"], ["-p", "rail"], ["-m"], ["--multirun"],
    ["-r"], ["--run"], ["--shell-completion", "install=bash"], ["-sc", "query=bash"], ["--help"], ["-h"],
    ["--hydra-help"], ["--version"], ["--"],
])
def test_flags_that_print_or_pick_run_or_sweep_pass(argv):
    screen_overrides(argv)


@pytest.mark.parametrize(("override", "says"), [
    ("vehicle=null", r"^vehicle=null: vehicle is a config group: its value names one of its options: none, .*"
                     r"not null; did you mean vehicle=none\?$"),
    ("study=null", r"^study=null: study is a config group: .*receptance.*, not null$"),
    ("rail=null", r"^rail=null: rail is a config group: .*ch5_timoshenko.*, not null$"),
    ("track=null", r"^track=null: track is a config group"),
    ("tracking=null", r"^tracking=null: tracking is a config group: its value names one of its options: default"),
    ("rail=5", r"^rail=5: rail is a config group: .*, not a number$"),
    ("rail=true", r"not a boolean$"),
    ("rail=[5]", r"^rail=\[5\]: .*not a number$"),
    ("rail={a:1}", r"^rail=\{'a': 1\}: .*not a mapping$"),
    ("rail=ch5_timoshenko,5", r"^rail='ch5_timoshenko,5': .*not a number$"),
    ("rail=range(1,3)", r"not a sweep of numbers$"),
    ("+tab8_2/position=1", r"^tab8_2/position=1: tab8_2/position is a config group: .*A, .*B"),
    ("hydra/launcher=null", r"^hydra/launcher=null: hydra/launcher is a config group: its value names one of its "
                            r"options, not null$"),
])
def test_a_config_group_given_no_name_is_one_line_naming_the_key(override, says):
    with pytest.raises(ConfigError, match=says):
        screen_overrides([override])


@pytest.mark.parametrize("override", [
    "seed=" + "9" * 400, "frequency.num=-" + "1" * 400, "track.positions=[0.0," + "9" * 400 + "]",
    "+x={a:[1," + "9" * 400 + "]}", "track.pad.stiffness=1e8," + "9" * 400, "frequency.num=range(1," + "9" * 400 + ")",
])
def test_integers_beyond_the_float_range_are_one_line(override):
    with pytest.raises(ConfigError, match=r"an integer of 40\d digits: beyond the float range") as info:
        screen_overrides([override])
    assert len(str(info.value)) < 300


def test_a_long_value_is_quoted_short():
    with pytest.raises(ConfigError) as info:
        screen_overrides(["+experiment=" + "../" * 40000])
    assert len(str(info.value)) < 400 and "…" in str(info.value)


def test_a_list_too_long_for_the_command_line_is_refused_at_once():
    """Issue 20 item 11: a 20 000-entry list took 30-37 s to refuse (Hydra's parser); now one line at once."""
    import time

    from railfw.config.overrides import MAX_LIST_ITEMS, screen_overrides
    from railfw.errors import ConfigError

    positions = ",".join(f"{0.6 * i:.1f}" for i in range(20_000))
    start = time.perf_counter()
    with pytest.raises(ConfigError, match="track.layout_file") as info:
        screen_overrides(["track.layout=explicit", f"track.positions=[{positions}]"])
    assert time.perf_counter() - start < 1.0
    assert info.value.key == "track.positions" and "20000 comma-separated items" in str(info.value)
    screen_overrides([f"track.positions=[{','.join(['0.6'] * MAX_LIST_ITEMS)}]"])  # at the limit: passes

