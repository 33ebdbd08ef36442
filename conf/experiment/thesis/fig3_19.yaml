# @package _global_
# Thesis Fig. 3.9 and 3.19 (sec. 3.3.3, 3.6): decay rate per wave of lateral vibration in the
# continuously supported UIC 60 rail, multiple beam I, chapter 3 track, damped (eta_r 0.01, eta_p 0.25,
# eta_b 0.6), 50-5000 Hz (dispersion study, decay_rate_per_wave = 8.686 |Im k|).
# Look for: wave I (lateral bending) rising steadily from ~0.5 dB/m at 1.5 kHz to ~2.5 dB/m at 3 kHz;
# wave II (torsion) with a decay peak of ~2.1 dB/m near 2.3 kHz; each wave's decay high below its
# cut-on and dropping sharply after it. Fig. 3.20 (eta_r = 0.005): add rail.loss_factor=0.005.
defaults:
  - override /rail: uic60_lateral
  - override /track: ch3_lateral
  - override /study: dispersion
rail:
  loss_factor: 0.01
study:
  support: supported
  damped: true
frequency:
  start: 50.0
  stop: 5000.0
  num: 991               # 5 Hz steps
  spacing: linear
