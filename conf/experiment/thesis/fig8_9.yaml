# @package _global_
# Thesis Fig. 8.9 (sec. 8.4.3): the load-stiffness curves of the soft, medium and stiff rail pads used
# for Table 8.2. The figure itself is not in the text: the medium and stiff curves are railfw's
# reconstruction from the numbers the text gives (conf/track/preload/{soft,medium,stiff}_pad.yaml,
# docs/theory/noise.md#medium-and-stiff-pads). This preset shows them where they act: the preload
# study of four 75 kN wheels (two bogies, medium ballast, mid-span and above-sleeper layouts) gives
# every support's pad preload and its dynamic stiffness on that pad's curve, one run per pad:
#   railfw -m +experiment=thesis/fig8_9        (track/preload@track=soft_pad,medium_pad,stiff_pad)
# A single run is the soft pad (Table 4.1).
defaults:
  - /track/preload@track: soft_pad
  - override /study: preload
vehicle:
  wheel_positions: [-3.6, -1.8, 1.8, 3.6]
  wheel_loads: [75.0e3, 75.0e3, 75.0e3, 75.0e3]
  wheel:
    model: none          # static loads only
track:
  preload:
    method: exact
    ballast: medium
    bending_stiffness: 6.4e6   # the thesis's static beam, EI = 6.4e6 N m^2 (ch. 4.3.2; the rail's own EI differs, docs/validation.md)
study:
  excitations: [midspan, sleeper]
hydra:
  sweeper:
    params:
      track/preload@track: soft_pad,medium_pad,stiff_pad
