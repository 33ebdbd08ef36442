# @package _global_
# Thesis Fig. 8.5: contact force per unit roughness at each wheel (variable contact_force; the plot
# shows it for 1 um), four models, wheels at mid-span. The run of thesis/fig8_15:
#   railfw -m +experiment=thesis/fig8_5 vehicle.preload=false,true study.passive_wheels=false,true
defaults:
  - /experiment/thesis/fig8_15
  - _self_
track:
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
hydra:
  sweeper:
    params:   # the cases of the figure: railfw -m +experiment=thesis/fig8_5
      vehicle.preload: false,true
      study.passive_wheels: false,true
