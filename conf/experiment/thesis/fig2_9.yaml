# @package _global_
# Thesis Fig. 2.9 (sec. 2.4.2): point receptance (head) and foot response of the continuously
# supported UIC 60 rail, double Timoshenko beam, track C (583.3 MN/m^2, 83.3 MN/m^2, 270 kg/m),
# no rail damping (eta_r = 0 as in sec. 2.4), 50-6500 Hz (receptance study).
# Look for: peaks near 80 Hz (track on the ballast), 520 Hz (rail on the pads) and 5600 Hz (foot
# flapping cut-on); foot_response ~ receptance below 2 kHz, up to ~10 times larger near 5600 Hz.
# Single Timoshenko comparison of Fig. 2.9: add rail=uic60_timoshenko rail.loss_factor=0.
defaults:
  - override /rail: uic60_double
  - override /track: ch2_ballasted
  - override /study: receptance
rail:
  loss_factor: 0.0
track:
  support: continuous
frequency:
  start: 50.0
  stop: 6500.0
  num: 6451              # 1 Hz steps: the undamped foot-flapping peak is sharp
  spacing: linear
