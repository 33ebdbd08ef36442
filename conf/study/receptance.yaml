# Point and transfer receptances, thesis decay rate, EN 15461-style track decay rate.
name: receptance
excitation: midspan      # midspan | sleeper
positions: [0.9, 1.8, 3.6]  # extra transfer-receptance positions, m from the excitation
decay_spans: 25          # thesis decay rate: level drop over decay_spans * spacing, per metre
tdr: true                # one-third-octave track decay rate at the 29 EN 15461 positions
tdr_limits: null         # null | iso3095: check the TDR against the ISO 3095:2013 reference-track limits (Fig. 3; needs tdr: true)
without_wheels: true     # with passive wheels (vehicle.*): also solve the track without them (receptance_unloaded, ...)
uncertainty:             # Monte Carlo over uncertain values (docs/uncertainty.md); off while parameters and calibration are null
  samples: 200           # Monte Carlo samples (sample k: SeedSequence(seed, spawn_key=(k, ...)))
  parameters: null       # {config key: {distribution: <scipy.stats name>, <its parameters>, relative: false}}
  quantiles: [0.05, 0.5, 0.95]   # probabilities of the reported quantiles
  measure: null          # {config key: value}: each sample also with this measure (a paired difference)
  calibration: null      # a calibration run's result.nc: its fitted values' joint normal as input
