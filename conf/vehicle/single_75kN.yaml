# One wheel of 75 kN static load at the excitation point (thesis ch. 4, Tables 4.3 and 4.5). It is the
# excited wheel, so there is no passive wheel on the rail: the loaded track only.
wheel_positions: [0.0]   # m from the excitation point
wheel_loads: [75.0e3]    # N
preload: true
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
