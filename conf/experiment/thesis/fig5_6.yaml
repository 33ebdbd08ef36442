# @package _global_
# Thesis Fig. 5.6: random ballast stiffness only (factor r on K_b, 2 sin^2 distribution on [0, 2]),
# sleeper spacing d = 0.6 m, excitation at mid-span: mean +- std of the point receptance level,
# decay rate over 25 spans and phase, and one random sample beside the uniform track.
# As the thesis: Timoshenko rail of ch. 5, N = 80 supports, 100 samples, 50-1500 Hz, the finite
# layout (free far field; the default periodic one continues the mean track instead).
defaults:
  - override /rail: ch5_timoshenko
  - override /track: ch5_ballasted
  - override /study: random_track
track:
  num_supports: 80
  random:
    ballast_factor: [0.0, 2.0]
study:
  excitation: midspan
  samples: 100
  decay_spans: 25
  plot_sample: 0        # the "specific random sample" of the figure's panel (d)
frequency:
  start: 50.0
  stop: 1500.0
  num: 1451
solver:
  far_field: free
