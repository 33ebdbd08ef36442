# The receptance study for several excitation positions in one Dataset (new dimension `excitation`),
# e.g. mid-span and above a sleeper as in thesis Fig. 2.12-2.13 and 3.12-3.15. Every receptance
# study key applies (positions, decay_spans, tdr); study.excitation is replaced by study.excitations.
defaults:
  - receptance
  - _self_
name: excitation_comparison
excitation: null                  # not used: see excitations
excitations: [midspan, sleeper]   # midspan | sleeper, each run in turn
