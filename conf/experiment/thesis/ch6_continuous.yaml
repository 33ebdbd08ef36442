# @package _global_
# Thesis chapter 6 (Fig. 6.2): continuously supported UIC 60, 50-5000 Hz; resonances ~80 and ~530 Hz.
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch6_ballasted
track:
  support: continuous
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951
