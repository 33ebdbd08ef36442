# @package _global_
# Table 8.2, starred cells: wheels above sleepers, 125 kN static load per wheel.
track:
  support: discrete
study:
  excitation: sleeper
  wheel_load: 125.0e3
