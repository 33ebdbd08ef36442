# @package track
# Soft rail pad (Pandrol studded 10 mm; thesis Table 4.1, the pad of chapters 4-8). Select with
# +track/preload=soft_pad; medium_pad and stiff_pad are the other pads of thesis ch. 8.4.3.
pad:
  stiffness: 68.8e6          # N/m, dynamic stiffness at the unloaded pad preload (clip 20 kN + rail 0.36 kN)
preload:
  pad_dynamic_ratio: 3.6     # dynamic / static
  pad_table:
    loads: [20e3, 30e3, 40e3, 60e3, 80e3]              # N
    static_stiffness: [19e6, 25e6, 37e6, 95e6, 200e6]  # N/m (Table 4.1)
