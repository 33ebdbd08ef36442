# @package _global_
# Thesis Fig. 7.3 (sec. 7.2.1): foundation deflection and reaction under four 75 kN wheels (bogie
# wheelbase b = 1.8 m, 2a = 3.6 m between the adjacent bogies of two wagons, centred on z = 0): the
# equivalent linear foundation (eq. 7.4-7.6, k fitted over +-7 m; dashed: reaction from the non-linear
# law at its deflection, dotted: k u), as the thesis, beside the exact non-linear multi-load solution
# (solid; converged domain, 8 m beyond the outer wheels), which the thesis could not compute.
# Medium ballast. Preload study (the thesis plots one half; the Dataset holds both). Static only.
defaults:
  - override /study: preload
vehicle:
  wheel_positions: [-3.6, -1.8, 1.8, 3.6]
  wheel_loads: [75.0e3, 75.0e3, 75.0e3, 75.0e3]
  wheel:
    model: none          # preload only (track type II): the wheels are static loads here
track:
  preload:
    method: exact
    domain_length: 8.0
    ballast: medium
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
study:
  excitations: [sleeper]
  linear_modulus: fit
