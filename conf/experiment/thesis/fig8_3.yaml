# @package _global_
# Thesis Fig. 8.3: rail point receptance at a central wheel (z = 1.8 m from the group centre, all
# wheels at mid-span) of the four track models; Dataset variable receptance (dim wheel). The run of
# thesis/fig8_15 (its header: train, track, simplifications); the four models as one multirun:
#   railfw -m +experiment=thesis/fig8_3 vehicle.preload=false,true study.passive_wheels=false,true
defaults:
  - /experiment/thesis/fig8_15
  - _self_
track:
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
hydra:
  sweeper:
    params:   # the cases of the figure: railfw -m +experiment=thesis/fig8_3
      vehicle.preload: false,true
      study.passive_wheels: false,true
