# Euler-Bernoulli rail (railfw-euler-bernoulli): the UIC 60 section of conf/rail/uic60_timoshenko.yaml
# without shear deformation and rotary inertia. Select it with railfw rail=euler_bernoulli; the
# Timoshenko presets' keys G and shear_coefficient are not needed (and would be ignored).
model: euler_bernoulli
E: 2.1e11               # Pa
density: 7850.0         # kg/m^3
area: 7.69e-3           # m^2
second_moment: 30.55e-6 # m^4
loss_factor: 0.01       # eta_r, on E
