# The paper's machine (preset paper) with the imperfections a real one has; every field not given here keeps the
# paper's value. Each value and its source: docs/model_parameters.md, "The paper_realistic preset". SI units.
drivetrain:
  errors:
    # radial runout F_r = 0.9 F_pT of ISO 1328-1:2013 class 6, eccentricity F_r / 2
    pinion_eccentricity: 16.0e-6
    pinion_eccentricity_phase: 0.7
    gear_eccentricity: 19.0e-6
    gear_eccentricity_phase: 2.1
    accuracy_grade: 6            # ISO 1328-1:2013 flank tolerance class of ground industrial gears
    tip_relief: 2.0e-6           # about the 2.3 um mesh deflection under the rated load
    seed: 1
  load:
    periodic_amplitude: 4.4      # 2 % of the rated 219 N m brake torque
    periodic_frequency: 5.0
    random_std: 2.2              # 1 % of it, band-limited
    random_bandwidth: 20.0
    seed: 1
sensor:
  noise_std: 0.005               # 0.5 mg broadband, a general-purpose IEPE accelerometer
  flicker_noise_std: 0.002
  sensitivity_error: 0.02        # within a calibration's +-2 %
  mounting_resonance: 12000.0    # a flat magnet mount
  mounting_damping: 0.05
  adc_range: 490.0               # +-5 V at 100 mV/g: +-50 g
  adc_bits: 24
  seed: 1
  housing_modes:                 # a cast housing's first panel modes, modal masses 20-50 kg
    - {natural_frequency: 1450.0, damping_ratio: 0.04, gain: 0.02}
    - {natural_frequency: 3400.0, damping_ratio: 0.03, gain: 0.05}
    - {natural_frequency: 6200.0, damping_ratio: 0.02, gain: 0.03}
current_sensor:                  # a closed-loop Hall current transducer per phase and a 16-bit ADC
  noise_std: 0.05                # 0.1 % of a 50 A transducer's nominal current, white
  adc_range: 100.0
  adc_bits: 16
  seed: 1
