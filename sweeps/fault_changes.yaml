# The recordings of drivetrain_lab.change_evaluation: a fault that appears, grows or goes 2.25 s into a 5 s
# recording, on three machines at the rated supply and under +-10 % random load. Seeds 11 and 12 set the
# threshold of the mark of a window that straddles a change; seeds 1 and 2 are the held-out machines it is
# measured on.
drivetrains: [paper, paper_realistic, small_50hz]
faults: ["healthy -> root_fracture_1 @ 2.25", "healthy -> root_fracture_2 @ 2.25", "healthy -> root_fracture_3 @ 2.25",
         "healthy -> root_fracture_4 @ 2.25", "healthy -> flank_fracture_1 @ 2.25", "healthy -> flank_fracture_2 @ 2.25",
         "healthy -> flank_fracture_3 @ 2.25", "healthy -> flank_fracture_4 @ 2.25",
         "healthy -> interior_fatigue_1 @ 2.25", "healthy -> interior_fatigue_2 @ 2.25",
         "root_fracture_2 -> root_fracture_3 @ 2.25", "root_fracture_3 -> healthy @ 2.25"]
operating_points:
  - {load_fraction: 1.0}
  - {load_fluctuation: {random_std: 11.0}}
seeds: [1, 2, 11, 12]
settle: 4.0
duration: 5.0
