# The healthy recordings the tooth signatures are calibrated with (drivetrain_lab.tooth_calibration): the
# paper_realistic machine with imperfection seeds the evaluation never uses (it takes seeds 1 and 2), at three
# steady supplies over the span the evaluation's sweep covers (50-60 Hz), each under the evaluation's +-10 % random
# load (a departure's shape then covers the loads a window can be taken at: docs/model_parameters.md), healthy for
# 70 s after its start, the first 60.5 s to declare healthy.
drivetrains: [paper_realistic]
faults: [healthy]
operating_points:
  - {supply_frequency: 50.0, load_fluctuation: {random_std: 11.0}}
  - {supply_frequency: 55.0, load_fluctuation: {random_std: 11.0}}
  - {supply_frequency: 60.0, load_fluctuation: {random_std: 11.0}}
seeds: [11, 12, 13, 14]
settle: 4.0
duration: 70.0
