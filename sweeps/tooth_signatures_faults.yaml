# The faulty recordings the tooth signatures are calibrated with (drivetrain_lab.tooth_calibration): every stage of
# every fault on the same machines, supplies and load as tooth_signatures_healthy.yaml (the same seeds: the same gears),
# 30 s each.
drivetrains: [paper_realistic]
faults: [root_fracture_1, root_fracture_2, root_fracture_3, root_fracture_4, flank_fracture_1, flank_fracture_2,
         flank_fracture_3, flank_fracture_4, interior_fatigue_1, interior_fatigue_2]
operating_points:
  - {supply_frequency: 50.0, load_fluctuation: {random_std: 11.0}}
  - {supply_frequency: 55.0, load_fluctuation: {random_std: 11.0}}
  - {supply_frequency: 60.0, load_fluctuation: {random_std: 11.0}}
seeds: [11, 12, 13, 14]
settle: 4.0
duration: 30.0
