# @package _global_
# Thesis Fig. 8.10: point receptance and decay rate of the unloaded track without wheels for the soft,
# medium and stiff pads (68.8 / 270 / 1191 MN/m), UIC 60 double Timoshenko rail on the chapter 8 track
# (ballast 151 MN/m, loss factor 1), N = 120, mid-span excitation, free far field. One multirun:
#   railfw -m +experiment=thesis/fig8_10 +track/preload=soft_pad,medium_pad,stiff_pad
# The decay rate is the level drop over one wagon length (33 spans) per metre ("average decay rate").
defaults:
  - override /rail: uic60_double
  - override /track: ch5_ballasted
track:
  num_supports: 120
  ballast:
    loss_factor: 1.0
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
study:
  excitation: midspan
  decay_spans: 33
  tdr: false
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951
solver:
  far_field: free
