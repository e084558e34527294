# The faulty recordings the tooth signatures are calibrated with (drivetrain_lab.tooth_calibration): every stage of
# every fault on the same machines as tooth_signatures_healthy.yaml (the same seeds: the same gears), 30 s each.
drivetrains: [paper_realistic]
faults: [root_fracture_1, root_fracture_2, root_fracture_3, root_fracture_4, flank_fracture_1, flank_fracture_2,
         flank_fracture_3, flank_fracture_4, interior_fatigue_1, interior_fatigue_2]
seeds: [11, 12]
settle: 4.0
duration: 30.0
