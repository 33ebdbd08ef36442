# @package _global_
# Thesis Figs 8.11-8.12: soft, medium and stiff pads (medium and stiff: reconstructed load-stiffness
# curves, docs/theory/noise.md section 7), track type IV, wheels at mid-span: receptance, contact force,
# rail head and sleeper velocity sums. One multirun:
#   railfw -m +experiment=thesis/fig8_11 track/preload=soft_pad,medium_pad,stiff_pad
defaults:
  - /experiment/thesis/fig8_15
  - _self_
track:
  preload:
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
hydra:
  sweeper:
    params:   # the cases of the figure: railfw -m +experiment=thesis/fig8_11
      track/preload: soft_pad,medium_pad,stiff_pad
