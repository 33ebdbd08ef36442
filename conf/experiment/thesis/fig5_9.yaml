# @package _global_
# Thesis Fig. 5.9: the narrower intervals -- spacing on [0.45, 0.75] m (std 0.05 m, close to a new
# track) and ballast factor on [0.5, 1.5] (std 0.18), excitation at mid-span; the mean receptance
# keeps a (blunter) pinned-pinned peak.
# As the thesis: Timoshenko rail of ch. 5, N = 80 supports, 100 samples, 50-1500 Hz, free far field.
defaults:
  - override /rail: ch5_timoshenko
  - override /track: ch5_ballasted
  - override /study: random_track
track:
  num_supports: 80
  random:
    spacing: [0.45, 0.75]
    ballast_factor: [0.5, 1.5]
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
