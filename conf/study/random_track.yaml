# Random track (thesis ch. 5): statistics over random sleeper spacing and support values.
# Set the random variables under track.random (e.g. track.random.spacing=[0.3,0.9]
# track.random.ballast_factor=[0.5,1.5]); sample k depends only on seed and k.
name: random_track
excitation: midspan      # midspan | sleeper
samples: 100             # random tracks (thesis: 100)
decay_spans: 25          # decay rate: level drop over decay_spans mean spans, per metre
plot_sample: 0           # the sample plotted beside the uniform track
vibration: false         # also sum |v|^2 dz over 39 spans and sum |v_s|^2 over 40 sleepers per unit force (eq. 5.8)
roughness: 1.0e-6        # m, roughness amplitude r: contact force -r/(alpha_W + alpha_C + alpha_R) per sample (eq. 5.7)
                         # with the excited wheel of vehicle.wheel.*, vehicle.contact.*; null: per unit force only
