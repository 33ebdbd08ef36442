# @package _global_
# Thesis Fig. 5.7: random sleeper spacing only (2 sin^2 distribution on [0.3, 0.9] m, mean 0.6 m,
# std 0.11 m), excitation at mid-span: mean +- std of level, decay rate and phase, one random
# sample beside the uniform track (the pinned-pinned peak is smeared out).
# As the thesis: Timoshenko rail of ch. 5, N = 80 supports, 100 samples, 50-1500 Hz, free far field.
defaults:
  - override /rail: ch5_timoshenko
  - override /track: ch5_ballasted
  - override /study: random_track
track:
  num_supports: 80
  random:
    spacing: [0.3, 0.9]
study:
  excitation: midspan
  samples: 100
  decay_spans: 25
  plot_sample: 0
frequency:
  start: 50.0
  stop: 1500.0
  num: 1451
solver:
  far_field: free
