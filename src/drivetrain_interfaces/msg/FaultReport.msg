# The fault detector's verdict on one analysis window, with the features it rests on.

string VERDICT_HEALTHY = "healthy"
string VERDICT_FAULT = "fault"
string VERDICT_UNDETERMINED = "fault_type_undetermined"
string VERDICT_NO_DATA = "no_data"

# stamp: simulated time of the window's first sample.
std_msgs/Header header

# Accelerometer-stream index of the window's first sample and the window length [-].
uint64 window_first_sample_index
uint32 window_sample_count

# One of the VERDICT_* constants [-].
string verdict

# Fault type (as in FaultState) and stage when the verdict is "fault"; "" and 0 otherwise. Stage 0 with a
# fault type: the evidence names the type but does not separate its stages [-].
string fault_type
uint8 stage

# Classifier confidence in [0, 1] [-].
float64 confidence

# Shaft (pinion) rotation frequency and mesh frequency used for the analysis [Hz].
float64 shaft_frequency
float64 mesh_frequency

# Sideband orders k of f_m + k*f_r1 (negative k: lower sidebands) and their levels relative to the mesh line [dB].
int32[] sideband_orders
float64[] sideband_levels_db

# Highest order k whose sidebands on both sides stand above the local noise floor [-].
uint32 sideband_extent

# Time-domain indicators of the window: RMS [m/s^2], kurtosis, crest factor, FM4 and NA4 [-].
float64 rms
float64 kurtosis
float64 crest_factor
float64 fm4
float64 na4

# Occupied phase-portrait area relative to the healthy baseline [-].
float64 phase_area_ratio

# The window's features' Mahalanobis distance from the healthy class (the calibration's healthy gear, or this
# machine's declared healthy windows) [-], and the distance over which the features call the window faulty [-];
# NaN without a verdict. A window is a fault where either this distance or the tooth departure below exceeds its
# threshold.
float64 healthy_distance
float64 healthy_distance_threshold

# The largest departure of one or two pinion pitches from this machine's own healthy average, over the last
# windows, relative to the median pitches' departure [-], and the departure its baseline takes as a fault [-];
# NaN before the machine has been declared healthy.
float64 tooth_departure
float64 tooth_departure_threshold

# The stator current's evidence over the same window (motor current signature analysis), NaN and empty without
# a motor/current stream: the supply line f_1 found in phase a's current [Hz], the orders k of f_1 + k*f_r1 read
# and their levels relative to the f_1 line [dB], and the local floor between those lines relative to it [dB].
float64 supply_frequency
int32[] current_sideband_orders
float64[] current_sideband_levels_db
float64 current_floor_db

# A tooth that changed while the window was taken (a fault that appeared, grew or went): the largest standardised
# contrast at one tooth between the window's turns before and after a split [-], the contrast at which the
# window is marked as straddling a change [-], where the change falls as a fraction of the window [-] (NaN
# unless marked), and the share of the window in the state the verdict names [-] (1 unless marked; the
# confidence is scaled by it). change_score is NaN for a window too short to split or not judged.
float64 change_score
float64 change_threshold
float64 change_fraction
float64 consistent_fraction

# Human-readable explanation of the verdict.
string summary
