# @package _global_
# Thesis Fig. 2.4 (sec. 2.3): dispersion of waves in the free UIC 60 rail, double Timoshenko beam,
# undamped, 0-7000 Hz (dispersion study). Look for: wave I (vertical bending) from 0 Hz, 7.8 rad/m
# at 2 kHz; wave II cutting on at 5106 Hz (head rotation, k = 0) and turning into foot flapping;
# wave III cutting on at the foot-flapping frequency 5576 Hz (thesis: ~5600 Hz, FE 5562 Hz); the
# fourth wave stays a near field (cut-on above 32 kHz). cuton_frequency holds the k = 0 values.
# Variants on the chapter 2 track (track C, continuous equivalent):
#   Fig. 2.6 (supported, undamped):          +experiment=thesis/fig2_4 study.support=supported
#   Fig. 2.7/2.8 (supported, pad/ballast damping, no rail damping as in sec. 2.4):
#                                            +experiment=thesis/fig2_4 study.support=supported study.damped=true
#   add rail.loss_factor=0.01 for the damped-rail curve of Fig. 2.15.
defaults:
  - override /rail: uic60_double
  - override /track: ch2_ballasted
  - override /study: dispersion
rail:
  loss_factor: 0.0       # sec. 2.4: no rail damping (only used when study.damped=true)
study:
  support: free
  damped: false
frequency:
  start: 5.0
  stop: 7000.0
  num: 1400              # 5 Hz steps
  spacing: linear
