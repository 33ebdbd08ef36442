# @package _global_
# Thesis Fig. 8.8: rail head and sleeper velocity sums per unit roughness, continuous model vs discrete
# (wheels above sleepers, at mid-span), track type IV: variables rail_velocity_sum, sleeper_velocity_sum of
# the thesis/fig8_7 runs (the same computation; Fig. 8.7 shows their receptance and contact_force):
#   railfw -m +experiment=thesis/fig8_8 +tab8_2/position=A,B,C
defaults:
  - /experiment/thesis/fig8_7
  - _self_
