# The healthy recordings DIRECTIONS_MARGIN (fault_detector_node.tooth_trend) was chosen on: the tooth calibration's
# paper_realistic machines (seeds 11-14, which the evaluation never judges) under the evaluation's random load
# (machine_conditions_healthy.yaml), 100 s each, the first 60.5 s declared healthy, the rest judged
# (docs/model_parameters.md).
drivetrains: [paper_realistic]
faults: [healthy]
operating_points:
  - {supply_frequency: 60.0, load_fluctuation: {random_std: 11.0}}
seeds: [11, 12, 13, 14]
settle: 4.0
duration: 100.0
