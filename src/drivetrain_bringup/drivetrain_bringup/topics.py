"""Topic names of the graph (relative, so that a namespace moves the whole graph; /clock and /diagnostics
are the standard absolute ones)."""

MOTOR_TORQUE = "motor/torque"  # WaveformBlock, electromagnetic torque [N*m] per integration step
MOTOR_SPEED = "motor/speed"  # WaveformBlock, rotor speed [rad/s] at 1 kHz
MOTOR_JOINT_STATE = "motor/joint_state"  # sensor_msgs/JointState of the motor shaft
GEAR_SHAFT_SPEED = "gear/shaft_speed"  # WaveformBlock, pinion shaft speed [rad/s] at the end of each block
GEAR_ACCELERATION = "gear/acceleration"  # WaveformBlock, bearing-housing accelerations [m/s^2]
GEAR_FAULT_STATE = "gear/fault_state"  # FaultState, ground truth, latched
DETECTOR_REPORT = "detector/report"  # FaultReport
CLOCK = "/clock"
DIAGNOSTICS = "/diagnostics"
