# @package _global_
# Thesis Fig. 5.10: as Fig. 5.8 (spacing on [0.3, 0.9] m, ballast factor on [0, 2]) with the five
# times stiffer pad K_p = 344 MN/m, excitation at mid-span: larger deviations near the
# pinned-pinned frequency, whose dip and rise in the decay rate the random spacing suppresses.
# As the thesis: Timoshenko rail of ch. 5, N = 80 supports, 100 samples, 50-1500 Hz, free far field.
defaults:
  - override /rail: ch5_timoshenko
  - override /track: ch5_ballasted
  - override /study: random_track
track:
  num_supports: 80
  pad:
    stiffness: 344e6
  random:
    spacing: [0.3, 0.9]
    ballast_factor: [0.0, 2.0]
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
