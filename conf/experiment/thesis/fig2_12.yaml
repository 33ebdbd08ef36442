# @package _global_
# Thesis Fig. 2.12-2.13 (sec. 2.5.3): point receptance and foot response of the discretely supported
# UIC 60 rail, double Timoshenko beam, track C, excitation at mid-span and above a sleeper in one
# Dataset (excitation_comparison study), rail damping eta_r = 0.01, 50-6500 Hz. 2N = 80 supports at
# mid-span, 2N + 1 = 81 above a sleeper as in the thesis (the EN 15461 TDR, which needs more, is off).
# Look for: peaks 1 (80 Hz) and 2 (520 Hz) for both excitations; 3: main pinned-pinned resonance at
# mid-span ~1050 Hz (a dip above a sleeper); 4: trough ~2800 Hz (wavelength = span) for both;
# 5: third pinned-pinned ~4600 Hz; 6: foot-flapping peak ~5600 Hz; 8: foot trough ~5700 Hz.
defaults:
  - override /rail: uic60_double
  - override /track: ch2_ballasted
  - override /study: excitation_comparison
rail:
  loss_factor: 0.01
track:
  support: discrete
  num_supports: 80
study:
  tdr: false
frequency:
  start: 50.0
  stop: 6500.0
  num: 6451              # 1 Hz steps (sharp pinned-pinned and foot-flapping features)
  spacing: linear
solver:
  far_field: free       # the thesis's finite layout of N supports
