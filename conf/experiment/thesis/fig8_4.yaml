# @package _global_
# Thesis Fig. 8.4: (a) alpha_W, alpha_C, alpha_R and their sum at a central wheel (mid-span), track
# type IV; (b) the sum for the four models. Variables receptance_sum, wheel_receptance,
# contact_receptance, receptance. The run of thesis/fig8_15; (b):
#   railfw -m +experiment=thesis/fig8_4 vehicle.preload=false,true study.passive_wheels=false,true
defaults:
  - /experiment/thesis/fig8_15
  - _self_
track:
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
hydra:
  sweeper:
    params:   # the cases of the figure: railfw -m +experiment=thesis/fig8_4
      vehicle.preload: false,true
      study.passive_wheels: false,true
