# @package _global_
# Thesis Table 4.6: dynamic pad and ballast stiffnesses (pad_stiffness, ballast_stiffness) under a single 125 kN wheel,
# load above a sleeper (supports 0-5) and at mid-span (supports 1-6), soft / medium / stiff static
# ballast; L = 4 m as in the thesis, PCHIP pad (Table 4.1, dynamic ratio 3.6), static ballast with
# the 1.3 monobloc factor (docs/theory/preload.md sections 1-2 and 6). One Dataset: dims
# ballast_class x excitation x support.
defaults:
  - override /study: preload
vehicle:
  wheel_positions: [0.0]
  wheel_loads: [125.0e3]
  wheel:
    model: none          # preload only (track type II): the wheel is a static load here
track:
  preload:
    method: exact
    domain_length: 4.0
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
study:
  excitations: [sleeper, midspan]
  ballast_classes: [soft, medium, stiff]
