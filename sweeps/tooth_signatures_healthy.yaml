# The healthy recordings the tooth signatures are calibrated with (drivetrain_lab.tooth_calibration): the
# paper_realistic machine with imperfection seeds the evaluation never uses (it takes seeds 1 and 2), healthy for
# 70 s after its start, the first 60.5 s to declare healthy.
drivetrains: [paper_realistic]
faults: [healthy]
seeds: [11, 12]
settle: 4.0
duration: 70.0
