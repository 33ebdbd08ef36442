# Ballasted track of thesis chapter 5: soft pads, unloaded, concrete monobloc sleepers.
support: discrete          # discrete | continuous (per-length values = per-support / spacing)
law: pad_sleeper_ballast   # support law plugin (railfw.supports)
spacing: 0.6               # m
num_supports: 200          # number of supports N (200: < 0.2 dB from the converged point receptance, docs/convergence.md)
pad:
  length: null             # m, pad length b along the rail: rotational stiffness b^2 K_p / 12 (Appendix A, vertical rails)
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
  ballast_static_coefficient: null   # N^(2/3)/m, a of k_b = a F^(1/3) for the static law (null: the ballast class)
  ballast_dynamic_coefficient: null  # N^(2/3)/m, the dynamic law (null: 1.3 x 210e6 / 11000^(1/3))
  clip_load: null          # N per pad (null: 20e3, eq. 4.10)
  rail_weight: null        # N of rail per span (null: 360)
  sleeper_weight: null     # N per half sleeper (null: 1500)
  bending_stiffness: null   # N m^2, E I of the static beam; null: the rail's (docs/theory/preload.md)
layout: uniform            # uniform | explicit (track.positions) | file (track.layout_file: CSV, docs/theory/random_track.md)
positions: null            # explicit layout: support positions, m from the excitation (sorted)
layout_file: null          # file layout: CSV with columns position [, pad_stiffness, pad_loss_factor, sleeper_mass, ...]
random:                    # random track (thesis ch. 5): statistics in study=random_track; one realisation elsewhere
  spacing: null            # [lo, hi] m: 2 sin^2(pi x) distribution (eq. 5.1); or {distribution: <scipy.stats name>, ...}
  ballast_factor: null     # random factor on ballast.stiffness, e.g. [0.5, 1.5]
  pad_factor: null         # random factor on pad.stiffness
  mass_factor: null        # random factor on sleeper.mass
  method: inverse_cdf      # inverse_cdf (exact) | table (the thesis's table method, sec. 5.2)
  table_size: 100          # table method: entries of the table
  sample: null             # receptance, train_noise, pass_by: compute realisation k of this random track (seed)
damper:                    # rail dampers in every span (docs/theory/dampers.md); model null: none
  model: null              # tuned_mass (or a railfw.dampers plugin)
  masses: null             # kg, one per mass
  frequencies: null        # Hz, each mass's tuning on its spring (k = m (2 pi f)^2)
  loss_factors: null       # of each spring
  offsets: null            # m from each support in +z: one damper per entry in every span
