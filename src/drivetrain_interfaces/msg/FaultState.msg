# Ground truth of the simulated pinion: which tooth fault the simulator applies, from which sample on.
# Published latched (TRANSIENT_LOCAL) whenever it changes.

string HEALTHY = "healthy"
string ROOT_FRACTURE = "root_fracture"
string FLANK_FRACTURE = "flank_fracture"
string INTERIOR_FATIGUE = "interior_fatigue"

# stamp: simulated time of the first sample the fault applies to.
std_msgs/Header header

# One of the constants above [-].
string fault_type

# Fault stage: 0 when healthy; 1..4 for root_fracture and flank_fracture, 1..2 for interior_fatigue [-].
uint8 stage

# Index (in the accelerometer stream) of the first sample simulated with this fault [-].
uint64 first_sample_index
