# @package _global_
# Thesis Fig. 8.12: rail head and sleeper velocity sums per unit roughness for soft, medium and stiff pads,
# track type IV, wheels at mid-span: variables rail_velocity_sum, sleeper_velocity_sum of the
# thesis/fig8_11 runs (the same computation; Fig. 8.11 shows their receptance and contact_force):
#   railfw -m +experiment=thesis/fig8_12 track/preload=soft_pad,medium_pad,stiff_pad
defaults:
  - /experiment/thesis/fig8_11
  - _self_
track:
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
