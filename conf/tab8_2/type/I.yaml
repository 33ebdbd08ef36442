# @package _global_
# Table 8.2 track type I: preload false, passive wheels false.
vehicle:
  preload: false
study:
  passive_wheels: false
