# One wheel of 75 kN static load at the excitation point (thesis ch. 4, Tables 4.3 and 4.5).
wheel_positions: [0.0]   # m from the excitation point
wheel_loads: [75.0e3]    # N
