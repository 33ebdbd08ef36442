# @package _global_
# Thesis Fig. 6.20-6.21: the Chilworth test track (UIC 60, d = 0.63 m, K_p 120 MN/m, eta_p 0.25,
# K_b 150 MN/m, eta_b 1.0, M_s 162 kg) with a bogie standing on it: two passive wheels, the first three
# spans (1.89 m) from the mid-span excitation, the second 1.8 m further at 3.675 m (a third of a span
# from the nearest sleeper, as measured), M_w = 600 kg, K_H = 684 MN/m (the bogie's lower static
# load). The thesis plots the point accelerance -omega^2 alpha of receptance (with the wheels) and
# receptance_unloaded (without; the rubber-block measurement). Regular spacing and N = 100 supports
# with the free far field (the real spans are irregular, the 36 m track has ends).
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch6_ballasted
track:
  support: discrete
  spacing: 0.63
  num_supports: 100
  pad:
    stiffness: 120e6
  ballast:
    stiffness: 150e6
    loss_factor: 1.0
  sleeper:
    mass: 162.0
vehicle:
  wheel_positions: [1.89, 3.675]
  wheel:
    model: simple
    mass: 600.0
    modal_stiffness: 4.39e9
  contact:
    stiffness: 684e6
study:
  excitation: midspan
  positions: [1.89, 3.675]
  tdr: false
frequency:
  start: 100.0
  stop: 4000.0
  num: 3901
solver:
  name: dense          # the thesis's Green's function superposition of supports and wheels
  far_field: free
