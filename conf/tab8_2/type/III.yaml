# @package _global_
# Table 8.2 track type III: preload false, passive wheels true.
vehicle:
  preload: false
study:
  passive_wheels: true
