# @package track
# Stiff rail pad of thesis ch. 8.4.3 -- a RECONSTRUCTION: the thesis's Fig. 8.9 is not in the text.
# Built from what the text gives: unloaded dynamic stiffness 1191 MN/m, dynamic/static ratio 2.3,
# maximum dynamic stiffness in the loaded area (pad preload near 50 kN) about 3 x the medium pad's.
# Static table = c * (soft table)^beta, beta = 0.193, c and beta fitted on the loaded track
# (wagon, 75 kN wheels, medium ballast, mid-span layout; docs/theory/noise.md#medium-and-stiff-pads).
pad:
  stiffness: 1191e6          # N/m, dynamic, at the unloaded preload 20.36 kN
preload:
  pad_dynamic_ratio: 2.3
  pad_table:
    loads: [20e3, 30e3, 40e3, 60e3, 80e3]                      # N
    static_stiffness: [517.1e6, 545.2e6, 587.9e6, 705.1e6, 813.9e6]  # N/m
