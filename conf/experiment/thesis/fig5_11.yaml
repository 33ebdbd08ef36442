# @package _global_
# Thesis Fig. 5.11: rail vibration sum |v|^2 dz over 39 spans (dz = d/4) and sleeper vibration
# sum |v_s|^2 over 40 sleepers (eq. 5.8) for 1 um roughness, mean +- std over 100 random tracks
# (spacing on [0.3, 0.9] m, ballast factor on [0, 2]) and the uniform track, excitation at
# mid-span; soft pad (panels a, b; track.pad.stiffness=344e6 gives panels c, d). Each sample's
# contact force F = -r / (alpha_W + alpha_C + alpha_R) (eq. 5.7) uses its own point receptance
# alpha_R and the thesis's wheel and contact of ch. 6 (6.2.3): the simple wheel, M_w = 600 kg on
# K_M = 4.39e9 N/m (eq. 6.9), and the linear contact spring K_H = 1.14e9 N/m (50 kN).
# As the thesis: N = 80, 50-1500 Hz, free far field; the sums per unit force are kept beside.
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
  roughness: 1.0e-6
vehicle:
  wheel:
    model: simple
    mass: 600.0
    modal_stiffness: 4.39e9
  contact:
    stiffness: 1.14e9
frequency:
  start: 50.0
  stop: 1500.0
  num: 1451
solver:
  far_field: free
