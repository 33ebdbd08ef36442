# Double Timoshenko beam, UIC 60, vertical (thesis ch. 2.2, eq. 2.1-2.8): head(+web) and foot beams
# joined by the foot-flapping stiffness k_f; foot-flapping cut-on 5576 Hz.
model: double_timoshenko
E: 2.1e11
G: 0.77e11
density: 7850.0
loss_factor: 0.01               # eta_r on E, G and k_f
head_area: 7.09e-3              # m^2
head_second_moment: 30.40e-6    # m^4
head_shear_coefficient: 0.45
foot_area: 0.60e-3
foot_second_moment: 0.118e-6
foot_shear_coefficient: 0.85
foot_stiffness: 5.33e9          # k_f, N/m^2
