# @package _global_
# Thesis Fig. 8.6: sum |v|^2 dz of rail head and foot (dz = d/4) and sum |v_s|^2 of the sleepers over a
# wagon length per unit roughness at every wheel (variables rail_velocity_sum, sleeper_velocity_sum),
# four models, wheels at mid-span. The run of thesis/fig8_15:
#   railfw -m +experiment=thesis/fig8_6 vehicle.preload=false,true study.passive_wheels=false,true
defaults:
  - /experiment/thesis/fig8_15
  - _self_
track:
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
hydra:
  sweeper:
    params:   # the cases of the figure: railfw -m +experiment=thesis/fig8_6
      vehicle.preload: false,true
      study.passive_wheels: false,true
