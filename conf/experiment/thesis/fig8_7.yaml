# @package _global_
# Thesis Figs 8.7-8.8: continuous model vs the discrete model with wheels above sleepers and at
# mid-span, track type IV (preload and wheel/rail interactions): receptance, contact_force, rail head
# and sleeper velocity sums. One multirun (position C: uniform foundation at the preload under the
# wheel nearest the group centre, ch. 8.4.2):
#   railfw -m +experiment=thesis/fig8_7 +tab8_2/position=A,B,C
defaults:
  - /experiment/thesis/fig8_15
  - _self_
track:
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
