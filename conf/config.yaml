# railfw primary configuration. Every value is SI (m, kg, N, Pa, Hz); per support for discrete tracks.
# The default study is the thesis's chapter 5 uniform track (point/transfer receptance, decay rates).
defaults:
  - rail: ch5_timoshenko
  - track: ch5_ballasted
  - study: receptance
  - vehicle: none
  - tracking: default
  - _self_

frequency:
  start: 50.0       # Hz
  stop: 1500.0      # Hz (inclusive)
  num: 1451
  spacing: linear   # linear | log
  values: null      # Hz: a list of exact frequencies (e.g. measured points); replaces start/stop/num/spacing
  file: null        # a CSV file of frequencies (column frequency or frequency_hz, Hz); replaces the grid

n_jobs: 2           # frequency-chunk worker processes (1 inside a parallel sweep job)
fitted: null        # a calibration's fitted.yaml: its values replace the configuration's (docs/calibration.md)
seed: 0
progress: auto      # auto (when stderr is a terminal) | true | false

parallel:           # where every map of a study runs (docs/scaling.md); results are identical on each
  backend: joblib   # joblib: this machine's cores (n_jobs) | dask: a Dask cluster (pip install 'railfw[dask]')
  address: null     # dask: null = a local cluster of n_jobs workers on 127.0.0.1 | tcp://host:8786 = a running scheduler

solver:
  name: auto        # auto | wave (O(N) scattering) | dense (Green's function superposition, any rail)
  far_field: periodic  # periodic: supports continue for ever (no truncation) | free: none beyond the N (thesis, dense)
  symmetry: auto    # dense solver: fold symmetric problems to half size (auto) or not (off)

paths:
  runs_dir: ${oc.env:RAILFW_RUNS_DIR,runs}

hydra:
  help:
    app_name: railfw
    header: |
      railfw: railway track vibration and rolling noise (receptances, decay rates, wheels, noise).
        railfw                                  the default study (chapter 5 track, receptance)
        railfw track.pad.stiffness=344e6        any value below, key=value (SI units)
        railfw -m track.pad.stiffness=1e8,3e8   a sweep (Hydra multirun), one MLflow run per job
        railfw +experiment=thesis/fig2_12       a thesis preset (the experiment/thesis group below)
        railfw +experiment=thesis/tab8_2 +tab8_2/position=B +tab8_2/type=I
                                                a cell of Table 8.2 (the README: all 48 as one sweep)
    footer: |
      Installed plugins: railfw-plugins. Documentation: README.md and docs/ of the railfw repository (the project's
      source distribution holds them too); thesis figures with their stated values: railfw-gallery --quick.
      Hydra's own options: railfw --hydra-help
    # $APP_CONFIG_GROUPS: Hydra's list of the groups; ${railfw_keys:}: every key with its unit (railfw.app.help)
    template: |
      ${hydra.help.header}
      == Configuration groups (group=option; experiment: +experiment=thesis/<name>) ==
      $APP_CONFIG_GROUPS
      == Keys (key=value on the command line; SI units; the composed configuration, its value and meaning) ==
      ${railfw_keys:}

      ${hydra.help.footer}
  run:
    dir: ${paths.runs_dir}/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
  sweep:
    dir: ${paths.runs_dir}/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S-%f}
    subdir: ${hydra.job.num}
  job:
    chdir: false
  callbacks:
    mlflow_sweep:
      _target_: railfw.app.hydra_callbacks.SweepCallback
