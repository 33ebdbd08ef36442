# Single Timoshenko beam for UIC 60, thesis chapters 6-8 (rho = 7850).
model: timoshenko
E: 2.1e11
G: 0.77e11
density: 7850.0
area: 7.69e-3
second_moment: 30.55e-6
shear_coefficient: 0.4
loss_factor: 0.01
