# Single Timoshenko beam, thesis chapter 5 (and 4.5 with E = 2.1e11): UIC 60 section, rho = 8000.
model: timoshenko
E: 2.1e11               # Pa
G: 0.77e11              # Pa
density: 8000.0         # kg/m^3
area: 7.69e-3           # m^2
second_moment: 30.55e-6 # m^4
shear_coefficient: 0.4
loss_factor: 0.01       # eta_r, on E and G
