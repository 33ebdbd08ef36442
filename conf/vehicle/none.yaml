# No vehicle: the unloaded track without wheels (every support as configured in track.*).
# Wheels: vehicle.wheel_positions=[1.8] puts a passive wheel (no load) 1.8 m from the excitation.
wheel_positions: []   # m from the excitation point (the axis of the support positions); z = 0: the excited wheel
wheel_loads: []       # N, static wheel loads, one per position, or []: the wheels do not preload the track
preload: true         # the loads preload the track (false: wheels only, thesis ch. 7 track type III)
wheel:                      # the passive wheels (railfw.wheels plugin): simple | modal | rigid | none
  model: simple
  mass: 600.0                # kg, all the unsprung mass (simple, rigid)
  modal_stiffness: 4.39e9    # N/m, K_M (simple; receptance zero at 430 Hz with 600 kg)
  modes: null                # modal: list of {frequency: Hz, modal_mass: kg, damping: loss factor}
  modes_file: null           # modal: or a CSV file with those three columns
contact:                     # wheel/rail contact spring
  stiffness: null            # N/m, linear; null: Hertz K_H = reference_stiffness (P / reference_load)^(1/3)
  reference_stiffness: 1.14e9   # N/m at the reference load (thesis 6.2.3)
  reference_load: 50.0e3        # N (a wheel without a static load takes the reference stiffness)
