# Multiple beam with the tuned parameters of thesis App. C (Table C1), matching the real UIC 60
# cut-ons (FE: 1358 and 4192 Hz); torsion constants used as given (web torsion included).
defaults:
  - uic60_lateral
  - _self_
web_second_moment: 0.572e-6
web_height: 0.095
head_half_height: 0.024
foot_half_height: 0.014
head_torsion_constant: 1.240e-6
foot_torsion_constant: 0.806e-6
include_web_torsion: false
