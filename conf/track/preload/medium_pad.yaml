# @package track
# Medium rail pad of thesis ch. 8.4.3 -- a RECONSTRUCTION: the thesis's Fig. 8.9 is not in the text.
# Built from what the text gives: unloaded dynamic stiffness 270 MN/m, dynamic/static ratio 3.6,
# maximum dynamic stiffness in the loaded area (pad preload near 50 kN) about 2.5 x the soft pad's.
# Static table = c * (soft table)^beta, beta = 0.553, c and beta fitted on the loaded track
# (wagon, 75 kN wheels, medium ballast, mid-span layout; docs/theory/noise.md#medium-and-stiff-pads).
pad:
  stiffness: 270e6           # N/m, dynamic, at the unloaded preload 20.36 kN
preload:
  pad_dynamic_ratio: 3.6
  pad_table:
    loads: [20e3, 30e3, 40e3, 60e3, 80e3]                   # N
    static_stiffness: [74.7e6, 86.9e6, 108.0e6, 181.8e6, 274.3e6]  # N/m
