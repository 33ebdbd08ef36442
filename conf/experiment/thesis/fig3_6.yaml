# @package _global_
# Thesis Fig. 3.6 (sec. 3.3.2): dispersion of waves in the free UIC 60 rail for lateral vibration,
# multiple beam I (I_w + 10 %), undamped, 0-5000 Hz (dispersion study).
# Look for: wave I (lateral bending) and wave II (torsion) from 0 Hz, wave III (first web bending,
# head and foot rotating out of phase) cutting on at 1299 Hz and wave IV (second web bending) at
# 3632 Hz (Table 3.1: 1299, 3632 Hz); two further near fields (cut-ons above 10 kHz).
# Variants on the chapter 3 track (continuous equivalent):
#   Fig. 3.7 (supported, undamped): +experiment=thesis/fig3_6 study.support=supported
#   Fig. 3.8/3.9 (supported, damped, eta_r 0.01): +experiment=thesis/fig3_19
# Multiple beam II (I_w as is, 1237/3460 Hz): add rail=uic60_lateral_iw; App. C tuned: rail=uic60_lateral_tuned.
defaults:
  - override /rail: uic60_lateral
  - override /track: ch3_lateral
  - override /study: dispersion
study:
  support: free
  damped: false
frequency:
  start: 5.0
  stop: 5000.0
  num: 1000              # 5 Hz steps
  spacing: linear
