# @package _global_
# Thesis Fig. 6.6(b): point receptances of the simple wheel (M_w = 600 kg, K_M = 4.39e9 N/m), the
# contact spring (K_H = 1.14e9 N/m, the thesis's 50 kN value) and the continuously supported UIC 60
# rail of chapter 6, and their sum alpha_W + alpha_C + alpha_R, with no other wheel on the rail: the
# roughness_response study (variables wheel_receptance, contact_receptance, receptance,
# receptance_sum). (c)/(d): add track.support=discrete solver.far_field=free study.excitation=midspan
# (or sleeper). (a) used an FE wheel: vehicle.wheel.model=modal with its modes (not published).
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch6_ballasted
  - override /study: roughness_response
track:
  support: continuous
vehicle:
  wheel_positions: []          # only the excited wheel at z = 0 (no static load: K_H is the reference)
  wheel:
    model: simple
    mass: 600.0
    modal_stiffness: 4.39e9
  contact:
    stiffness: 1.14e9
frequency:
  start: 50.0
  stop: 5000.0
  num: 4951
