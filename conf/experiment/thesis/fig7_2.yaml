# @package _global_
# Thesis Fig. 7.2 (sec. 7.2.1): foundation deflection and reaction under one 75 kN wheel: the
# non-linear model (exact beam solution, L = 4 m as the thesis's ch. 4 method) against the
# equivalent linear foundation of eq. 7.4-7.6 (k fitted over +-7 m), whose reaction is taken from the
# non-linear law at the linear deflection (mixed_reaction) and, for comparison, k u (linear_reaction).
# Medium ballast (as Fig. 4.7; ch. 7 does not name the class). Preload study; static only.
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
  linear_modulus: fit
