# @package _global_
# Thesis Fig. 3.12, 3.14-3.15 (sec. 3.5.3): lateral point and cross receptances of the discretely
# supported UIC 60 rail, multiple beam I, chapter 3 track (K_p 50 MN/m, K_pr 0.654 MN m, K_b 80 MN/m,
# M_s 162 kg, d 0.6 m), excitation at mid-span and above a sleeper (excitation_comparison study),
# 50-5000 Hz; 2N = 80 supports at mid-span, 81 above a sleeper (the EN 15461 TDR is off).
# Look for: below ~400 Hz both excitations alike and like Fig. 3.10; a-a': lateral bending
# pinned-pinned ~500 Hz (peak at mid-span, trough above a sleeper); b-b': torsional pinned-pinned
# ~850-900 Hz in the foot displacement; c-c': web-bending pinned-pinned ~1700 Hz in the rotations;
# troughs d, e near 1600 and 2400-2600 Hz; sharp cut-on peaks near 1400 and 3600 Hz.
defaults:
  - override /rail: uic60_lateral
  - override /track: ch3_lateral
  - override /study: excitation_comparison
track:
  support: discrete
  num_supports: 80
study:
  tdr: false
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951              # 1 Hz steps (sharp pinned-pinned and cut-on peaks)
  spacing: linear
solver:
  far_field: free       # the thesis's finite layout of N supports
