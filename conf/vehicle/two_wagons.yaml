# Two coupled bogie wagons (thesis Fig. 6.15, 7.1, 8.2 geometry): eight wheels, bogie wheelbase 1.8 m,
# 3.6 m between the adjacent bogies at the coupling, 12.6 m between the inner wheels of one wagon
# (wagon length 19.8 m), 75 kN each, the coupling at the excitation point. The wheels preload the track
# and stand on it as passive wheels (track type IV). A long track is needed: track.num_supports >= 80.
wheel_positions: [-18.0, -16.2, -3.6, -1.8, 1.8, 3.6, 16.2, 18.0]   # m from the excitation point
wheel_loads: [75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3, 75.0e3]   # N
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
