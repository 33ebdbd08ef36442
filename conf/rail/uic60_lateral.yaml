# Multiple beam I (thesis ch. 3.2.4; docs/theory/rail_models.md): simplified UIC 60, lateral; web I_w + 10 %.
# Web-bending cut-ons 1299 and 3632 Hz.
model: multi_beam
E: 2.1e11
G: 0.77e11
density: 7850.0
loss_factor: 0.01
head_area: 2.847e-3             # m^2
head_second_moment: 1.264e-6    # m^4, lateral bending
head_polar_moment: 1.625e-6     # m^4
head_torsion_constant: 0.9549e-6
foot_area: 2.625e-3
foot_second_moment: 4.921e-6
foot_polar_moment: 4.988e-6
foot_torsion_constant: 0.2471e-6
head_shear_coefficient: 0.85
foot_shear_coefficient: 0.85
web_area: 2.166e-3
web_second_moment: 0.630e-6     # m^4 per m of rail (0.5716e-6 + 10 %)
web_torsion_constant: 0.2338e-6
web_height: 0.114               # m
head_half_height: 0.0195        # m
foot_half_height: 0.00875       # m
include_web_torsion: true       # J_h + J_w/3, J_f + 2 J_w/3
