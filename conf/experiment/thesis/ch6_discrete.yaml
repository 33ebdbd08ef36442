# @package _global_
# Thesis chapter 6 (Fig. 6.3): discretely supported UIC 60, 50-5000 Hz; pinned-pinned ~1050, 2800, 4600 Hz.
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch6_ballasted
track:
  support: discrete
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951
solver:
  far_field: free       # the thesis's finite layout of N supports
