# The healthy recordings the vote on the type (fault_detector_node.type_vote) was chosen on: the tooth
# signatures' calibration machines (paper_realistic, seeds 11-14, never judged by the evaluation) under the
# evaluation's 60-50-60 Hz supply sweep (sweeps/machine_conditions_*.yaml), as long as its healthy recordings.
drivetrains: [paper_realistic]
faults: [healthy]
operating_points:
  - {supply_profile: "0:60, 4:60, 8:50, 12:60, 16:50, 20:60, 24:50, 28:60, 32:50, 36:60, 40:50, 44:60, 48:50, 52:60, 56:50, 60:60, 64:50, 68:60, 72:50, 76:60, 80:50, 84:60, 88:50, 92:60, 96:50, 100:60, 104:50"}
seeds: [11, 12, 13, 14]
settle: 4.0
duration: 100.0
