# The stage-1 (and one stage-2) recordings DIRECTIONS_MARGIN's cost was measured on: the machines and condition of
# margin_load_healthy.yaml, 30 s each after the start.
drivetrains: [paper_realistic]
faults: [root_fracture_1, flank_fracture_1, interior_fatigue_1, root_fracture_2]
operating_points:
  - {supply_frequency: 60.0, load_fluctuation: {random_std: 11.0}}
seeds: [11, 12, 13, 14]
settle: 4.0
duration: 30.0
