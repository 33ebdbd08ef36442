# Train noise (thesis ch. 8): a train on the loaded track, every wheel excited by its own uncorrelated
# roughness; rail (head, foot) and sleeper vibration summed over a wagon length, sound power of rail and
# sleepers in one-third-octave bands and A-weighted. Needs solver.far_field=free on discrete tracks.
name: train_noise
excitation: midspan        # midspan | sleeper: where the wheels stand (thesis B / A); continuous: track.support
groups: 3                  # groups of wheels one wagon length apart (Fig. 8.2: 3), odd
group: [-3.6, -1.8, 1.8, 3.6]   # m from a group centre: two bogies (wheelbase 1.8 m) of adjacent wagons
wagon_length: 19.8         # m: group spacing and the length of the response window
wheel_load: 75.0e3         # N, static load per wheel (null: no static load)
passive_wheels: true       # the other wheels stand on the rail (track types III, IV); false: I, II
per_span: 4                # rail points per span in sum |v|^2 dz (dz = d/4)
speed: 27.78               # m/s (100 km/h)
roughness:
  wheel: {model: cnossos_wheel, brake: cast_iron}
  rail: {model: iso3095_limit}
  contact_filter: {model: none}
  offset_db: 0.0           # dB on the combined spectrum (e.g. an uncertain roughness, docs/uncertainty.md)
radiation:
  rail: {model: cylinder}
  sleeper: {model: sleeper_piston}
  wheel: null              # e.g. {model: wheel_disc}: the wheels' own radiation (a `wheel` component; the thesis has none)
foot_share: 0.5            # share of the rail's radiation carried by the foot velocity (rest: head)
velocity_convention: mean_square   # mean_square | thesis_peak (the thesis's -3.0 dB, sec. 8.4.3; docs/validation.md)
bands: [50, 5000]          # first and last nominal one-third-octave band centres, Hz
uncertainty:             # Monte Carlo over uncertain values (docs/uncertainty.md); off while parameters and calibration are null
  samples: 200           # Monte Carlo samples (sample k: SeedSequence(seed, spawn_key=(k, ...)))
  parameters: null       # {config key: {distribution: <scipy.stats name>, <its parameters>, relative: false}}
  quantiles: [0.05, 0.5, 0.95]   # probabilities of the reported quantiles
  measure: null          # {config key: value}: each sample also with this measure (a paired difference)
  calibration: null      # a calibration run's result.nc: its fitted values' joint normal as input
