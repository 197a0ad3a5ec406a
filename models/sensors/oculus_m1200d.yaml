# Blueprint Subsea Oculus M1200d in its high-frequency mode. Read by sim/sonar/sonar_spec.cpp;
# units are in the key names. Assumptions: the array numbers below follow the task's
# simplification (130 deg x 20 deg, 512 beams, 30 m at 1.2 MHz); the real unit narrows its sector
# in the high-frequency mode, and the recorded test log in shared/data/real/oculus_m1200d is a
# 256-beam, +-30 deg, 2.84 mm-bin ping.
name: oculus_m1200d
model: Oculus M1200d (1.2 MHz)
array:
  beams: 512
  horizontal_fov_deg: 130.0
  # Assumption: 0.4 deg horizontal resolution at 1.2 MHz (wider than the 0.25 deg spacing).
  beam_width_deg: 0.4
  vertical_aperture_deg: 20.0
  tilt_deg: 10.0
ping:
  frequency_khz: 1200.0
  # Assumption: a 20 us pulse (1.5 cm range blur).
  pulse_length_us: 20.0
  # Assumption: up to 40 Hz at short range; the round trip to 30 m allows 25 Hz.
  max_rate_hz: 40.0
range:
  range_bins: 1000
  min_range_m: 0.1
  max_range_m: 30.0
acoustics:
  sound_speed_mps: 1500.0
  # Assumption: about 0.4 dB/m one way at 1.2 MHz in sea water (Francois-Garrison order).
  absorption_db_per_m: 0.4
  source_level_db: 206.0
  noise_level_db: 60.0
display:
  # Assumption: a fixed gain that puts a diffuse pool floor mid-scale with 40 log r TVG.
  gain_db: -62.0
  tvg_log_coefficient: 40.0
  display_range_db: 60.0
