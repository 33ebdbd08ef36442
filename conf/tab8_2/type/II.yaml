# @package _global_
# Table 8.2 track type II: preload true, passive wheels false.
vehicle:
  preload: true
study:
  passive_wheels: false
