# Track of thesis chapter 6 (and chapter 2, track C): moderate pads, concrete sleepers.
# Continuous equivalent: 583 MN/m^2, 83.3 MN/m^2, 270 kg/m at d = 0.6 m.
support: discrete
law: pad_sleeper_ballast
spacing: 0.6
num_supports: 200
pad:
  stiffness: 350e6
  loss_factor: 0.25
  rotational_stiffness: 0.0
sleeper:
  mass: 162.0
ballast:
  stiffness: 50e6
  loss_factor: 1.0
