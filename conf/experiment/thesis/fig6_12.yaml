# @package _global_
# Thesis Fig. 6_12: discretely supported UIC 60 rail of chapter 6 (d = 0.6 m, K_p 350 MN/m,
# M_s 162 kg, K_b 50 MN/m, eta_b 1.0), excitation (a) at mid-span and (b) above a sleeper, one passive
# wheel 1.8 m away (three spans: at mid-span resp. above a sleeper as well); point receptances with and without the wheel (receptance, receptance_unloaded): at mid-span
# the first pinned-pinned peak (~1050 Hz) is cancelled by the wheel.
# The 3.6 m case: vehicle.wheel_positions=[3.6]. Simple wheel, K_H = 1.14e9 N/m, no preload; the
# thesis's finite layout of N = 200 supports (free far field).
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch6_ballasted
  - override /study: excitation_comparison
track:
  support: discrete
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
  positions: [-1.8, 0.9, 1.8, 3.6]
  tdr: false
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951
solver:
  name: dense          # the thesis's Green's function superposition of supports and wheels
  far_field: free
