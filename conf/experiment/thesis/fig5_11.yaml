# @package _global_
# Thesis Fig. 5.11: rail vibration sum |v|^2 dz over 39 spans (dz = d/4) and sleeper vibration
# sum |v_s|^2 over 40 sleepers (eq. 5.8), mean +- std over 100 random tracks (spacing on [0.3, 0.9]
# m, ballast factor on [0, 2]) and the uniform track, excitation at mid-span; soft pad (panels a, b;
# track.pad.stiffness=344e6 gives panels c, d).
# Simplified: the sums are per unit contact force; the thesis scales them by |F|^2 for 1 um
# roughness, F = -r / (alpha_W + alpha_C + alpha_R) (eq. 5.7), which needs the wheel and contact
# receptances (railfw.kernels.vibration.contact_force). N = 80, 50-1500 Hz, free far field.
defaults:
  - override /rail: ch5_timoshenko
  - override /track: ch5_ballasted
  - override /study: random_track
track:
  num_supports: 80
  random:
    spacing: [0.3, 0.9]
    ballast_factor: [0.0, 2.0]
study:
  excitation: midspan
  samples: 100
  decay_spans: 25
  plot_sample: 0
  vibration: true
frequency:
  start: 50.0
  stop: 1500.0
  num: 1451
solver:
  far_field: free
