# Tritech Gemini 720i class multibeam imaging sonar, the seed's unit (DESIGN.md section 4,
# dissertation section 5.3.1). Read by sim/sonar/sonar_spec.cpp; units are in the key names.
name: gemini_720i
model: Tritech Gemini 720i
array:
  # Data sheet: 256 beams over a 120 deg horizontal sector, about 20 deg vertical beamwidth.
  beams: 256
  horizontal_fov_deg: 120.0
  # Assumption: the -3 dB width of one beam equals the beam spacing, 120 / 256 = 0.47 deg
  # (the data sheet gives 0.5 deg angular resolution).
  beam_width_deg: 0.5
  vertical_aperture_deg: 20.0
  # DESIGN.md: the transducer is tilted about 10 deg down on the vehicle.
  tilt_deg: 10.0
ping:
  frequency_khz: 720.0
  # Assumption: a 50 us pulse, a range blur c T / 2 = 3.75 cm, about one 3 cm bin.
  pulse_length_us: 50.0
  # The seed logged 20 Hz; the round trip to 30 m allows 25 Hz.
  max_rate_hz: 20.0
range:
  # The unit reaches 120 m (6.25 Hz round trip); pool and bay inspection in the seed ran at 20 Hz,
  # which allows at most 37 m, so the window here is 30 m in 1000 bins (3 cm).
  range_bins: 1000
  min_range_m: 0.2
  max_range_m: 30.0
acoustics:
  sound_speed_mps: 1500.0
  # DESIGN.md: 0.22 dB/m at 720 kHz in sea water at 10 C (one way).
  absorption_db_per_m: 0.22
  # Assumptions: a source level typical of 700 kHz imaging sonars, and the noise floor of the
  # gained image.
  source_level_db: 206.0
  noise_level_db: 60.0
display:
  # Assumption: a fixed gain that puts a diffuse pool floor mid-scale with 40 log r TVG.
  gain_db: -62.0
  tvg_log_coefficient: 40.0
  display_range_db: 60.0
