# Two adjacent bogies of two wagons (thesis ch. 7.2, docs/theory/preload.md section 8): four wheels,
# wheelbase 1.8 m, 3.6 m between the adjacent bogies' inner wheels, 75 kN each, centred on the
# excitation point.
wheel_positions: [-3.6, -1.8, 1.8, 3.6]          # m from the excitation point
wheel_loads: [75.0e3, 75.0e3, 75.0e3, 75.0e3]    # N
