# The healthy recordings the mesh band's reading over a sweep was chosen on (fault_detector_node.tooth_trend): the
# tooth calibration's paper_realistic machines (seeds 11-14, which the evaluation never judges) under the
# evaluation's 60-50-60 Hz sweep (machine_conditions_healthy.yaml), 100 s each, the first 60.5 s declared healthy,
# the rest judged (docs/model_parameters.md).
drivetrains: [paper_realistic]
faults: [healthy]
operating_points:
  - {supply_profile: "0:60, 4:60, 8:50, 12:60, 16:50, 20:60, 24:50, 28:60, 32:50, 36:60, 40:50, 44:60, 48:50, 52:60, 56:50, 60:60, 64:50, 68:60, 72:50, 76:60, 80:50, 84:60, 88:50, 92:60, 96:50, 100:60, 104:50"}
seeds: [11, 12, 13, 14]
settle: 4.0
duration: 100.0
