# @package _global_
# Thesis chapter 5 (sec. 5.4): uniform track, 50-1500 Hz; pinned-pinned peak 1045 Hz, first resonance ~130 Hz.
defaults:
  - override /rail: ch5_timoshenko
  - override /track: ch5_ballasted
frequency:
  start: 50.0
  stop: 1500.0
  num: 1451
solver:
  far_field: free       # the thesis's finite layout of N supports
