# @package _global_
# Thesis Fig. 6.7 (and 6.10): one passive wheel on the continuously supported UIC 60 rail of chapter 6,
# 1.8 m from the excitation: interaction force |P/F| (interaction_force, peak ~0.60 near 870 Hz), point
# receptance with and without the wheel (receptance, receptance_unloaded), transfer receptances at
# -1.8, 0.9, 1.8, 3.6 m (Fig. 6.10). The 3.6 m curve: vehicle.wheel_positions=[3.6]; both at once:
#   railfw -m +experiment=thesis/fig6_7 vehicle.wheel_positions=[1.8],[3.6]
# Simple wheel (eq. 6.9), K_H = 1.14e9 N/m; the track is not preloaded (chapter 6).
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch6_ballasted
track:
  support: continuous
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
vehicle:
  wheel_positions: [1.8]       # m from the excitation; no load: passive wheel, no preload
  wheel:
    model: simple
    mass: 600.0
    modal_stiffness: 4.39e9
  contact:
    stiffness: 1.14e9
study:
  positions: [-1.8, 0.9, 1.8, 3.6]
  tdr: false
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951
hydra:
  sweeper:
    params:   # the cases of the figure: railfw -m +experiment=thesis/fig6_7
      vehicle.wheel_positions: '[1.8],[3.6]'
