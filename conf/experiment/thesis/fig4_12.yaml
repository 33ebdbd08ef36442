# @package _global_
# Thesis Fig. 4.12 (sec. 4.5.2): point receptance amplitude and phase under one 125 kN wheel at the
# excitation point, (a) mid-span and (b) above a sleeper (excitation_comparison study), for the
# varying stiffness foundation (each support at its preload, stiff static ballast, L = 4 m as Tables
# 4.6), the uniform soft (unloaded) and the uniform stiff foundation (every support as the one under
# the wheel). Ch. 4 rail (E = 2.0e11, rho = 8000, A = 0.75e-2, I = 3.2e-5), M_s = 150 kg,
# eta_p = 0.25, eta_b = 0.6, N = 40 (41 above a sleeper), 50-1500 Hz.
# The three foundations are three runs of this preset, one sweep:
#   railfw -m +experiment=thesis/fig4_12        (track.preload.foundation=varying,uniform_soft,uniform_stiff)
# compare them in MLflow (docs/theory/preload.md section 13). A single run is the varying foundation.
# The thesis's finite layout (solver.far_field=free, N supports); the decay rate is taken over
# 9 spans only (not part of the figure: 40 supports cover 9 spans plus the 10-span margin).
# Simplified: preloads from the beam solution at every support (the thesis kept
# Table 4.6's values at six supports each side and unloaded ones beyond; ours beyond the sixth are
# within 0.05 kN of unloaded).
# Preload only: the wheel has no dynamics here (thesis ch. 4).
defaults:
  - override /rail: ch4_timoshenko
  - override /study: excitation_comparison
vehicle:
  wheel_positions: [0.0]
  wheel_loads: [125.0e3]
  wheel:
    model: none          # preload only (track type II): the wheels are static loads here
track:
  num_supports: 40
  preload:
    method: exact
    domain_length: 4.0
    ballast: stiff
    foundation: varying
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
study:
  tdr: false
  decay_spans: 9
  positions: []
frequency:
  start: 50.0
  stop: 1500.0
  num: 1451
solver:
  far_field: free       # the thesis's finite layout of N supports
hydra:
  sweeper:
    params:
      track.preload.foundation: varying,uniform_soft,uniform_stiff
