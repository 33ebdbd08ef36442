# @package _global_
# Thesis Fig. 4.14 (sec. 4.5.2): decay rate over 30 spans (18 m) under one 75 kN wheel at the
# excitation point, (a) mid-span and (b) above a sleeper (excitation_comparison study), for the
# varying stiffness foundation (stiff static ballast, L = 4 m), the uniform soft (unloaded) and the
# uniform stiff foundation. Ch. 4 rail (E = 2.0e11, rho = 8000, A = 0.75e-2, I = 3.2e-5),
# M_s = 150 kg, eta_p = 0.25, eta_b = 0.6, 50-1500 Hz.
# The three foundations are three runs of this preset, one sweep:
#   railfw -m +experiment=thesis/fig4_14        (track.preload.foundation=varying,uniform_soft,uniform_stiff)
# A single run is the varying foundation. For 125 kN (Fig. 4.15): vehicle.wheel_loads=[125e3].
# Simplified: N = 81 (82 at mid-span), finite layout (solver.far_field=free): the thesis's
# 60 supports end at the 18 m decay position, which needs 10 spans of supports beyond it here;
# preloads from the beam solution at every support.
# Preload only: the wheel has no dynamics here (thesis ch. 4).
defaults:
  - override /rail: ch4_timoshenko
  - override /study: excitation_comparison
vehicle:
  wheel_positions: [0.0]
  wheel_loads: [75.0e3]
  wheel:
    model: none          # preload only (track type II): the wheels are static loads here
track:
  num_supports: 81
  preload:
    method: exact
    domain_length: 4.0
    ballast: stiff
    foundation: varying
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
study:
  tdr: false
  decay_spans: 30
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
