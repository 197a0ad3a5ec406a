# Sound Metrics ARIS Explorer 3000 in its 3 MHz (high-frequency) mode. Read by
# sim/sonar/sonar_spec.cpp; units are in the key names.
name: aris_3000
model: ARIS Explorer 3000 (3 MHz)
array:
  # Data sheet: 128 beams over a 30 deg sector, 14 deg vertical beamwidth.
  beams: 128
  horizontal_fov_deg: 30.0
  # Assumption: 0.25 deg horizontal resolution, about the beam spacing 30 / 128 = 0.23 deg.
  beam_width_deg: 0.25
  vertical_aperture_deg: 14.0
  tilt_deg: 10.0
ping:
  frequency_khz: 3000.0
  # Assumption: a 10 us pulse (7.5 mm range blur).
  pulse_length_us: 10.0
  # Assumption: up to 15 frames/s; the round trip to 15 m allows 50 Hz.
  max_rate_hz: 15.0
range:
  # Assumption: about 15 m of useful range at 3 MHz, in 1000 samples (1.5 cm).
  range_bins: 1000
  min_range_m: 0.7
  max_range_m: 15.0
acoustics:
  sound_speed_mps: 1500.0
  # Assumption: about 1 dB/m one way at 3 MHz in sea water (Francois-Garrison order).
  absorption_db_per_m: 1.0
  source_level_db: 206.0
  noise_level_db: 60.0
display:
  # Assumption: a fixed gain that puts a diffuse floor mid-scale with 40 log r TVG.
  gain_db: -62.0
  tvg_log_coefficient: 40.0
  display_range_db: 60.0
