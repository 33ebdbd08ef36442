# @package _global_
# Thesis Fig. 3.13 (sec. 3.5.3): as Fig. 3.12 (thesis/fig3_12) with span length d = 0.7 m instead of
# 0.6 m, the per-support values unchanged. Look for: the pinned-pinned peak/trough pair a-a' and the
# unexplained features 1-3 / 1'-3' all move to lower frequencies (bending pinned-pinned ~500 -> ~400 Hz).
defaults:
  - thesis/fig3_12
track:
  spacing: 0.7
