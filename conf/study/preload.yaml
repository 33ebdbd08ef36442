# Static preload of the track under the vehicle's wheels (thesis ch. 4.3-4.4, 7.2): deflection,
# per-support pad and ballast preloads and their dynamic stiffnesses. Needs wheels (e.g. vehicle=single_75kN).
name: preload
excitations: [sleeper]   # support layouts: sleeper (a support at z = 0) and/or midspan (Fig. 4.8)
ballast_classes: null    # static ballast classes solved in turn, e.g. [soft, medium, stiff]; null: track.preload.ballast
linear_modulus: fit      # linear foundation set beside the solution: fit (eq. 7.6) | equal_deflection (eq. 4.8, Fig. 4.7)
