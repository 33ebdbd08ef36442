# @package _global_
# Table 8.2 excitation position B: wheels at mid-span, discrete supports.
track:
  support: discrete
study:
  excitation: midspan
  wheel_load: 75.0e3
