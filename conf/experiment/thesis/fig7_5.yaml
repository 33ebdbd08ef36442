# @package _global_
# Thesis Fig. 7.4-7.5 (sec. 7.2.2): pad and ballast preloads and preloaded dynamic stiffnesses per
# support under four 75 kN wheels (1.8 m bogie wheelbase, 3.6 m between the bogies), wheels above
# sleepers and at mid-span, by the thesis's equivalent linear method (eq. 7.4-7.6; the exact solution,
# track.preload.method=exact, differs by up to 1.5 kN, docs/theory/preload.md section 8). Pad: 3.6 x
# Table 4.1 static stiffness; ballast: 200 Hz Hertz law x 1.3. Medium static ballast. Preload study:
# the plot's last two panels are Fig. 7.5 (o above a sleeper, s at mid-span). Static only.
defaults:
  - override /study: preload
vehicle:
  wheel_positions: [-3.6, -1.8, 1.8, 3.6]
  wheel_loads: [75.0e3, 75.0e3, 75.0e3, 75.0e3]
  wheel:
    model: none          # preload only (track type II): the wheels are static loads here
track:
  preload:
    method: equivalent_linear
    ballast: medium
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
study:
  excitations: [sleeper, midspan]
