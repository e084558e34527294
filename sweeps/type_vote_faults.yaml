# The fault recordings the vote on the type was chosen on: the machines and condition of type_vote_healthy.yaml,
# 30 s each after the start, as the evaluation's fault recordings under the sweep.
drivetrains: [paper_realistic]
faults: [root_fracture_1, root_fracture_2, root_fracture_3, root_fracture_4, flank_fracture_1, flank_fracture_2,
         flank_fracture_3, flank_fracture_4, interior_fatigue_1, interior_fatigue_2]
operating_points:
  - {supply_profile: "0:60, 4:60, 8:50, 12:60, 16:50, 20:60, 24:50, 28:60, 32:50, 36:60, 40:50, 44:60, 48:50, 52:60, 56:50, 60:60, 64:50, 68:60, 72:50, 76:60, 80:50, 84:60, 88:50, 92:60, 96:50, 100:60, 104:50"}
seeds: [11, 12, 13, 14]
settle: 4.0
duration: 30.0
