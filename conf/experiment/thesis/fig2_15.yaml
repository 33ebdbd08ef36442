# @package _global_
# Thesis Fig. 2.15 (sec. 2.5.4): decay rate of vertical vibration along the rail, 100-5000 Hz, from
# the discretely supported double Timoshenko beam (eta_r = 0.01, track C): the level drop from the
# excitation (mid-span) to 25 spans (15 m) away, divided by 15 m -- variable decay_rate of the
# receptance study. 2N = 80 supports as in the thesis; the EN 15461 TDR (needs > 133) is off.
# Look for: high decay (several dB/m) below ~300 Hz, falling to a few tenths of a dB/m above 1 kHz,
# with the pinned-pinned dip near 1050 Hz; the rail damping keeps it above ~0.5 dB/m at high frequency.
# The continuous-model curves of Fig. 2.15 are the bending wave (wave I) of the dispersion study:
#   without rail damping: +experiment=thesis/fig2_4 study.support=supported study.damped=true
#                         frequency.start=100 frequency.stop=5000 frequency.num=981
#   with eta_r = 0.01:    the same plus rail.loss_factor=0.01
#   single Timoshenko:    the first plus rail=uic60_timoshenko rail.loss_factor=0
defaults:
  - override /rail: uic60_double
  - override /track: ch2_ballasted
  - override /study: receptance
rail:
  loss_factor: 0.01
track:
  support: discrete
  num_supports: 80
study:
  excitation: midspan
  decay_spans: 25
  tdr: false
frequency:
  start: 100.0
  stop: 5000.0
  num: 400
  spacing: log
solver:
  far_field: free       # the thesis's finite layout of N supports
