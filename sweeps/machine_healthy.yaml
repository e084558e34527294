# The healthy recordings of drivetrain_lab.machine_evaluation: each machine (preset x seed: its own pitch errors)
# healthy for 100 s after its start, the first 60.5 s to declare healthy, the rest to count false alarms on.
drivetrains: [paper_realistic, small_50hz, small_50hz_realistic]
faults: [healthy]
seeds: [1, 2]
settle: 4.0
duration: 100.0
