# Velodyne HDL-64E S2, as in KITTI (10 Hz). Read by sim/lidar/sensor_spec.cpp; units are in the
# key names. Elevations, points per second, azimuth steps, range and divergence: DESIGN.md
# section 4. Real units deviate slightly per laser (KITTI ships no per-laser table); these are the
# nominal blocks.
name: hdl64e_s2
model: Velodyne HDL-64E S2
lasers:
  # Laser ids 0..31: the upper block, +2.0 deg down to -8.33 deg in 1/3 deg steps;
  # ids 32..63: the lower block, -8.83 deg down to -24.33 deg in 1/2 deg steps.
  elevation_deg: [2.0000, 1.6667, 1.3333, 1.0000, 0.6667, 0.3333, 0.0000, -0.3333,
                  -0.6667, -1.0000, -1.3333, -1.6667, -2.0000, -2.3333, -2.6667, -3.0000,
                  -3.3333, -3.6667, -4.0000, -4.3333, -4.6667, -5.0000, -5.3333, -5.6667,
                  -6.0000, -6.3333, -6.6667, -7.0000, -7.3333, -7.6667, -8.0000, -8.3333,
                  -8.8300, -9.3300, -9.8300, -10.3300, -10.8300, -11.3300, -11.8300, -12.3300,
                  -12.8300, -13.3300, -13.8300, -14.3300, -14.8300, -15.3300, -15.8300, -16.3300,
                  -16.8300, -17.3300, -17.8300, -18.3300, -18.8300, -19.3300, -19.8300, -20.3300,
                  -20.8300, -21.3300, -21.8300, -22.3300, -22.8300, -23.3300, -23.8300, -24.3300]
  # Timing assumption (the S2 manual gives no per-laser schedule we can cite): the upper and the
  # lower block fire in parallel, one laser of each block at a time, so laser k and laser 32 + k
  # fire together at k * 1.5 us; one cycle of 64 points takes 48 us. That gives 1.333 M points/s
  # and 2083 firings per revolution at 10 Hz, the figures of DESIGN.md section 4.
  firing_blocks: 2
timing:
  laser_spacing_us: 1.5
  firing_cycle_us: 48.0
  rotation_rate_hz: 10.0
range:
  # Assumption: the same minimum range as the HDL-32E; KITTI scans hold few points under 2 m.
  min_range_m: 0.05
  max_range_m: 120.0
  # The S2 reports distance in 2 mm units.
  resolution_m: 0.002
beam:
  divergence_mrad: 2.0
noise:
  # HDL-64E S2 data sheet: accuracy < 2 cm (one sigma).
  range_sigma_m: 0.02
  # Assumption: residual per-laser offset after calibration of about 1 cm, the order found by
  # Glennie and Lichti, "Static calibration and analysis of the Velodyne HDL-64E S2" (2010).
  laser_bias_sigma_m: 0.01
  bias_seed: 64
intensity:
  # Assumption: as hdl32e.yaml (calibrated reflectivity: diffuse 0..100, specular up to 255).
  diffuse_scale: 100.0
  specular_scale: 255.0
  specular_exponent: 50.0
  reference_range_m: 10.0
  range_exponent: 0.5
drop:
  base_probability: 0.005
  # HDL-64E S2 data sheet: range 50 m for pavement (reflectivity about 0.10) and 120 m for cars
  # and foliage (about 0.80). Taken as 50% detection at rho = 0.1, 50 m: 0.1 * (10 / 50)^2.
  detection_threshold: 0.004
  detection_softness: 0.3
