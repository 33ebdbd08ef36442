# @package _global_
# Table 8.2 track type IV: preload true, passive wheels true.
vehicle:
  preload: true
study:
  passive_wheels: true
