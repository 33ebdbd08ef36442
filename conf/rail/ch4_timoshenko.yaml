# Single Timoshenko beam of thesis chapter 4 (E = 2.0e11, A = 0.75e-2, I = 3.2e-5).
model: timoshenko
E: 2.0e11
G: 0.77e11
density: 8000.0
area: 7.5e-3
second_moment: 3.2e-5
shear_coefficient: 0.4
loss_factor: 0.01
