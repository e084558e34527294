# The small_50hz machine with the imperfections a real one has, chosen as paper_realistic's are (the same tolerance
# class, relief rule, load fluctuation in per cent of the rated torque, housing and sensors); every field not given
# here keeps small_50hz's value. Each value and its source: docs/model_parameters.md, "The small_50hz_realistic
# preset". SI units.
based_on: small_50hz
drivetrain:
  errors:
    # radial runout F_r = 0.9 F_pT of ISO 1328-1:2013 class 6 (d = 75 and 219 mm, m = 3 mm), eccentricity F_r / 2
    pinion_eccentricity: 12.1e-6
    pinion_eccentricity_phase: 1.9
    gear_eccentricity: 14.4e-6
    gear_eccentricity_phase: 0.4
    accuracy_grade: 6            # ISO 1328-1:2013 flank tolerance class of ground industrial gears
    tip_relief: 2.8e-6           # about the 2.76 um mesh deflection under the rated load
    seed: 1
  load:
    periodic_amplitude: 1.9      # 2 % of the rated 95.4 N m brake torque
    periodic_frequency: 5.0
    random_std: 0.95             # 1 % of it, band-limited
    random_bandwidth: 20.0
    seed: 1
sensor:
  noise_std: 0.005               # 0.5 mg broadband, a general-purpose IEPE accelerometer
  flicker_noise_std: 0.002
  sensitivity_error: -0.015      # within a calibration's +-2 %
  mounting_resonance: 12000.0    # a flat magnet mount
  mounting_damping: 0.05
  adc_range: 490.0               # +-5 V at 100 mV/g: +-50 g
  adc_bits: 24
  seed: 1
  housing_modes:                 # a cast housing's first panel modes, between the 300 Hz mesh's harmonics
    - {natural_frequency: 1450.0, damping_ratio: 0.04, gain: 0.02}
    - {natural_frequency: 3400.0, damping_ratio: 0.03, gain: 0.05}
    - {natural_frequency: 6200.0, damping_ratio: 0.02, gain: 0.03}
current_sensor:                  # a closed-loop Hall current transducer per phase and a 16-bit ADC
  noise_std: 0.025               # 0.1 % of a 25 A transducer's nominal current (the motor's 12.7 A), white
  adc_range: 50.0
  adc_bits: 16
  seed: 1
