# Velodyne HDL-32E, as in NCLT (10 Hz). Read by sim/lidar/sensor_spec.cpp; units are in the key
# names. Elevation table, firing timing, rate and range: DESIGN.md section 4 (HDL-32E user's manual).
name: hdl32e
model: Velodyne HDL-32E
lasers:
  # Elevation by laser id 0..31 (the order of the data packets), degrees.
  elevation_deg: [-30.67, -9.33, -29.33, -8.00, -28.00, -6.67, -26.67, -5.33,
                  -25.33, -4.00, -24.00, -2.67, -22.67, -1.33, -21.33, 0.00,
                  -20.00, 1.33, -18.67, 2.67, -17.33, 4.00, -16.00, 5.33,
                  -14.67, 6.67, -13.33, 8.00, -12.00, 9.33, -10.67, 10.67]
  # All 32 lasers fire one after the other, 1.152 us apart, within one 46.08 us cycle.
  firing_blocks: 1
timing:
  laser_spacing_us: 1.152
  firing_cycle_us: 46.08
  rotation_rate_hz: 10.0
range:
  min_range_m: 0.05
  max_range_m: 100.0
  resolution_m: 0.002
beam:
  # Assumption: not in the documents we cite; taken equal to the HDL-64E S2's (about 2 mrad).
  divergence_mrad: 2.0
noise:
  # HDL-32E data sheet: accuracy < 2 cm (one sigma at 25 m).
  range_sigma_m: 0.02
  # Assumption: a residual per-laser range offset of about 1 cm after factory calibration, the
  # order Glennie and Lichti (2010) report for the HDL-64E S2 static calibration.
  laser_bias_sigma_m: 0.01
  bias_seed: 32
intensity:
  # Assumption, after the calibrated-reflectivity convention of Velodyne: diffuse targets of
  # reflectivity 0..1 map to 0..100, specular / retro-reflective ones above 100 (up to 255).
  diffuse_scale: 100.0
  specular_scale: 255.0
  specular_exponent: 50.0
  reference_range_m: 10.0
  # Assumption: the device compensates most of the 1/r^2 loss; what is left falls off as
  # (reference / r)^0.5 beyond the reference range.
  range_exponent: 0.5
drop:
  # Assumption: 0.5% of the returns are lost regardless of the target (electronics, sun).
  base_probability: 0.005
  # Detection on the received power rho * optical(theta) * (reference / r)^2: 50% detection at
  # this power, logistic in ln(power) with this width. Assumption: 50% at rho = 0.1, 40 m.
  detection_threshold: 0.00625
  detection_softness: 0.3
