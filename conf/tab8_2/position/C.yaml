# @package _global_
# Table 8.2 excitation position C: the continuously supported model (uniform foundation; loaded: at
# the preload under the wheel nearest the centre, ch. 8.4.2).
track:
  support: continuous
study:
  excitation: midspan
  wheel_load: 75.0e3
