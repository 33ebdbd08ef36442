# Ballasted track of thesis chapter 5: soft pads, unloaded, concrete monobloc sleepers.
support: discrete          # discrete | continuous (per-length values = per-support / spacing)
law: pad_sleeper_ballast   # support law plugin (railfw.supports)
spacing: 0.6               # m
num_supports: 200          # < 0.2 dB from the converged point receptance (docs/convergence.md)
pad:
  stiffness: 68.8e6        # N/m per support
  loss_factor: 0.25
  rotational_stiffness: 0.0  # N m/rad per support (lateral models)
sleeper:
  mass: 150.0              # kg per support (half sleeper)
ballast:
  stiffness: 151e6         # N/m per support
  loss_factor: 0.6
preload:                   # static wheel loads (vehicle.*): preload-dependent pads and ballast (docs/theory/preload.md)
  method: exact            # exact (beam on the non-linear foundation) | equivalent_linear (eq. 7.4-7.6)
  domain_length: 8.0       # m beyond the outer wheels (converged; the thesis used 4.0)
  ballast: medium          # static ballast class: soft | medium | stiff
  pad_dynamic_ratio: 3.6   # dynamic / static pad stiffness
  pad_table: null          # null: Table 4.1; else {loads: [N...], static_stiffness: [N/m...]}
  pad_table_file: null     # or a CSV file: columns preload (N), static stiffness (N/m)
  foundation: varying      # varying (each support at its preload) | uniform_soft (unloaded) | uniform_stiff (as under the wheel)
