# @package _global_
# Table 8.2 excitation position A: wheels above sleepers, discrete supports.
track:
  support: discrete
study:
  excitation: sleeper
  wheel_load: 75.0e3
