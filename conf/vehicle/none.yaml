# No vehicle: the unloaded track (every support as configured in track.*).
wheel_positions: []   # m from the excitation point (the axis of the support positions)
wheel_loads: []       # N, static wheel loads, one per position
