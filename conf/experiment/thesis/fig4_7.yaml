# @package _global_
# Thesis Fig. 4.7 (sec. 4.3.2): foundation deflection and reaction under one 75 kN wheel, medium
# ballast: the non-linear foundation (exact beam solution, L = 4 m as the thesis) beside the linear
# foundation of equal largest deflection (eq. 4.8; thesis k = 28.71 MN/m^2, railfw 30.11 MN/m^2, the
# thesis figure is indicative to about 5 %, docs/theory/preload.md section 7). Preload study: the
# plot's first two panels are the figure (solid: non-linear, dashed / dotted: linear deflection and
# k u); the Dataset holds linear_modulus, linear_deflection, linear_reaction. Static only.
defaults:
  - override /study: preload
vehicle:
  wheel_positions: [0.0]
  wheel_loads: [75.0e3]
  wheel:
    model: none          # preload only (track type II): the wheels are static loads here
track:
  preload:
    method: exact
    domain_length: 4.0
    ballast: medium
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
study:
  excitations: [sleeper]
  linear_modulus: equal_deflection
