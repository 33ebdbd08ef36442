# @package _global_
# Thesis Fig. 7.8(b): decay rate over one wagon length (19.8 m) to the right of the excitation at the
# wheel z_L2 above a sleeper, chapter 5/7 track (N = 100, free far field), three groups of four 75 kN
# wheels. z_L2 is an inner wheel of the centre group (sec. 7.4.3: the rail there "can receive the waves
# reflected by the closer wheels from both sides"): wheels 1.8 m to its left and 3.6 m to its right;
# z_L1, the outer wheel, is thesis/fig7_6. The groups are 19.8 m apart, so the decay point (19.8 m) is
# the corresponding wheel of the next group. This run (track type IV) gives decay_rate (preloaded
# foundation and wheel/rail interactions) and decay_rate_unloaded (preloaded foundation only);
# vehicle.preload=false gives the wheels-only and the unloaded, wheel-free curves. All four:
#   railfw -m +experiment=thesis/fig7_8 vehicle.preload=true,false
# The wheels add several dB/m between ~350 and 850 Hz (metric max_decay_rate_increase). (a), decay to
# the left: transfer_receptance at -19.8 m (study.positions; the other three are the group's other
# wheels). Simple wheel, K_H = 1.14e9 N/m (Table 8.1); equivalent linear preload (eq. 7.4-7.6).
defaults:
  - override /rail: uic60_timoshenko
  - override /track: ch5_ballasted
track:
  num_supports: 100
  preload:
    method: equivalent_linear
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
vehicle:
  wheel_positions: [-21.6, -19.8, -16.2, -14.4, -1.8, 0.0, 3.6, 5.4, 18.0, 19.8, 23.4, 25.2]   # z_L2 at 0
  wheel_loads: [75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3]
  preload: true
  wheel:
    model: simple
    mass: 600.0
    modal_stiffness: 4.39e9
  contact:
    stiffness: 1.14e9
study:
  excitation: sleeper
  positions: [-19.8, -1.8, 3.6, 5.4]
  decay_spans: 33             # 19.8 m
  tdr: false
frequency:
  start: 100.0
  stop: 5000.0
  num: 4901
solver:
  name: dense          # the thesis's Green's function superposition of supports and wheels
  far_field: free
hydra:
  sweeper:
    params:   # the cases of the figure: railfw -m +experiment=thesis/fig7_8
      vehicle.preload: true,false
