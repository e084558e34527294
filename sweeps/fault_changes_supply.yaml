# The recordings of drivetrain_lab.change_evaluation under a changing supply: the faults of fault_changes.yaml on
# paper_realistic while the supply ramps from 60 down to 50 Hz over 4-8 s of the run and back up after (the
# recording spans 4-9 s).
drivetrains: [paper_realistic]
faults: ["healthy -> root_fracture_1 @ 2.25", "healthy -> root_fracture_2 @ 2.25", "healthy -> root_fracture_3 @ 2.25",
         "healthy -> root_fracture_4 @ 2.25", "healthy -> flank_fracture_1 @ 2.25", "healthy -> flank_fracture_2 @ 2.25",
         "healthy -> flank_fracture_3 @ 2.25", "healthy -> flank_fracture_4 @ 2.25",
         "healthy -> interior_fatigue_1 @ 2.25", "healthy -> interior_fatigue_2 @ 2.25",
         "root_fracture_2 -> root_fracture_3 @ 2.25", "root_fracture_3 -> healthy @ 2.25"]
operating_points:
  - {supply_profile: "0:60, 4:60, 8:50, 12:60"}
seeds: [1, 2, 11, 12]
settle: 4.0
duration: 5.0
