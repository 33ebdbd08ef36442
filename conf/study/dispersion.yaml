# Dispersion of a rail's waves (thesis Fig. 2.4, 2.6-2.8, 3.6-3.9, 3.19): branch-tracked complex
# wavenumbers vs frequency, decay rate per wave (8.686 |Im k|, eq. 2.24), free-rail cut-on frequencies.
name: dispersion
support: free              # free | supported (continuous foundation from track: per-support values / spacing)
damped: true               # false: rail.loss_factor, track.pad.loss_factor, track.ballast.loss_factor set to 0
reference_frequency: null  # Hz where waves are numbered I, II, ... and labelled; null = frequency.stop
