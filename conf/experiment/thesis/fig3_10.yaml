# @package _global_
# Thesis Fig. 3.10-3.11 (sec. 3.4.3): lateral point receptance (top of the head) and cross receptances
# of the continuously supported UIC 60 rail, multiple beam I, chapter 3 track (k_p 83.3 MN/m^2,
# k_pr 1.09 MN, k_b 133.3 MN/m^2, m_s 270 kg/m), eta_r 0.01, eta_p 0.25, eta_b 0.6, 50-5000 Hz.
# Look for: well-damped peaks near 100 Hz (track on the ballast), 160 Hz (rail on the pads), 380 Hz
# (torsion on the pad rotational stiffness) and sharp ones near 1400 and 3600 Hz (web-bending cut-ons,
# raised a little by the foundation above the free 1299 Hz). cross_receptance: head above foot mostly.
defaults:
  - override /rail: uic60_lateral
  - override /track: ch3_lateral
  - override /study: receptance
track:
  support: continuous
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951              # 1 Hz steps (sharp web-bending cut-on peaks)
  spacing: linear
