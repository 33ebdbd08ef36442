# @package _global_
# Thesis Fig. 8.4: (a) alpha_W, alpha_C, alpha_R and their sum at a central wheel (mid-span), track
# type IV; (b) the sum for the four models. Variables receptance_sum, wheel_receptance,
# contact_receptance, receptance. The run of thesis/fig8_15; (b):
#   railfw -m +experiment=thesis/fig8_4 vehicle.preload=false,true study.passive_wheels=false,true
defaults:
  - /experiment/thesis/fig8_15
  - _self_
