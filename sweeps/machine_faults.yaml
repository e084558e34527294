# The faulty recordings of drivetrain_lab.machine_evaluation: every stage of every fault on the same machines as
# machine_healthy.yaml (the same seeds: the same gears), 30 s each after the start (the tooth trend's long
# horizon is 20.5 s).
drivetrains: [paper_realistic, small_50hz, small_50hz_realistic]
faults: [root_fracture_1, root_fracture_2, root_fracture_3, root_fracture_4, flank_fracture_1, flank_fracture_2,
         flank_fracture_3, flank_fracture_4, interior_fatigue_1, interior_fatigue_2]
seeds: [1, 2]
settle: 4.0
duration: 30.0
