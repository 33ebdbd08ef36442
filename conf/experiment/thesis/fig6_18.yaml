# @package _global_
# Thesis Fig. 6.18: discretely supported UIC 60 rail of chapter 6 (d = 0.6 m, N = 200, free far field)
# with the four wheels of a pair of bogies (wheelbase 1.8 m, 3.64 m between the bogies), excitation at
# the wheel z_L1, (a) at mid-span, (b) above a sleeper: receptances at the four contacts (receptance;
# transfer_receptance at -1.8, 3.64, 5.44 m), with and without the wheels. Fig. 6.19 (excitation at
# z_L2): vehicle.wheel_positions=[0.0,1.8,5.44,7.24] study.positions=[1.8,5.44,7.24]. The 3.64 m
# bogie gap puts two wheels 0.04 m off mid-span / the sleeper, as in the thesis. Simple wheel,
# K_H = 1.14e9 N/m, no preload.
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch6_ballasted
  - override /study: excitation_comparison
track:
  support: discrete
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
vehicle:
  wheel_positions: [-1.8, 0.0, 3.64, 5.44]
  wheel:
    model: simple
    mass: 600.0
    modal_stiffness: 4.39e9
  contact:
    stiffness: 1.14e9
study:
  positions: [-1.8, 3.64, 5.44]
  tdr: false
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951
solver:
  name: dense          # the thesis's Green's function superposition of supports and wheels
  far_field: free
