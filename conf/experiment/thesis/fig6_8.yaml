# @package _global_
# Thesis Fig. 6.8: ratio of the point receptance amplitudes with and without one passive wheel,
# continuously supported UIC 60 rail of chapter 6 (receptance_ratio; metric max_receptance_ratio):
# ~1.38 near 930 Hz for the wheel at 1.8 m (this preset), ~1.23 near 1040 Hz at 3.6 m:
#   railfw -m +experiment=thesis/fig6_8 vehicle.wheel_positions=[1.8],[3.6]
# Simple wheel (eq. 6.9), K_H = 1.14e9 N/m, no preload (chapter 6).
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch6_ballasted
track:
  support: continuous
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
vehicle:
  wheel_positions: [1.8]
  wheel:
    model: simple
    mass: 600.0
    modal_stiffness: 4.39e9
  contact:
    stiffness: 1.14e9
study:
  tdr: false
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951
hydra:
  sweeper:
    params:   # the cases of the figure: railfw -m +experiment=thesis/fig6_8
      vehicle.wheel_positions: '[1.8],[3.6]'
