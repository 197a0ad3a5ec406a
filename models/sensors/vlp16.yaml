# Velodyne VLP-16 (Puck), 10 Hz. Read by sim/lidar/sensor_spec.cpp; units are in the key names.
# Elevations, timing and range: VLP-16 user manual (16 lasers, -15..+15 deg in 2 deg steps, one
# laser every 2.304 us, one firing sequence every 55.296 us).
name: vlp16
model: Velodyne VLP-16
lasers:
  # Elevation by laser id 0..15; the device interleaves them (id 0 at -15, id 1 at +1, ...).
  elevation_deg: [-15.0, 1.0, -13.0, 3.0, -11.0, 5.0, -9.0, 7.0,
                  -7.0, 9.0, -5.0, 11.0, -3.0, 13.0, -1.0, 15.0]
  firing_blocks: 1
timing:
  laser_spacing_us: 2.304
  firing_cycle_us: 55.296
  rotation_rate_hz: 10.0
range:
  # Assumption: same minimum as the HDL-32E.
  min_range_m: 0.05
  max_range_m: 100.0
  # 3 mm as specified for this project. (The VLP-16 packet format counts distance in 2 mm units.)
  resolution_m: 0.003
beam:
  # VLP-16 user manual: about 3 mrad (horizontal); used for both axes here.
  divergence_mrad: 3.0
noise:
  # VLP-16 data sheet: range accuracy up to +-3 cm (typical); taken as 2 sigma.
  range_sigma_m: 0.015
  # Assumption, as hdl32e.yaml.
  laser_bias_sigma_m: 0.01
  bias_seed: 16
intensity:
  # Assumption: as hdl32e.yaml.
  diffuse_scale: 100.0
  specular_scale: 255.0
  specular_exponent: 50.0
  reference_range_m: 10.0
  range_exponent: 0.5
drop:
  base_probability: 0.005
  # Assumption: 50% detection at rho = 0.1, 40 m.
  detection_threshold: 0.00625
  detection_softness: 0.3
