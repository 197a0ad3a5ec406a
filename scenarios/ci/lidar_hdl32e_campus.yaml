# A Segway-like platform with an HDL-32E crossing a small campus (the NCLT setting): three sweeps
# with every effect and the DAE's training noise on.
name: lidar-hdl32e-campus
description: >
  Three HDL-32E sweeps from a two-wheeled platform driving along the campus path, with range
  noise, ray drop, intensity quantisation, spurious returns and 15 % training noise.
runner: lidar
seed: 11
world:
  kind: campus
  seed: 3
  size_m: 120
  campus:
    tree_count: 30
    pedestrian_count: 6
platform:
  kind: segway
  waypoints:
    - {x_m: 36, y_m: -20, speed_mps: 2.5}
    - {x_m: 36, y_m: 0, speed_mps: 2.5}
    - {x_m: 36, y_m: 20, speed_mps: 2.5}
lidar:
  sensor: hdl32e
  mount_xyz_m: [0, 0, 1.1]
  sweeps: 3
  start_s: 2.0
  options:
    spurious_return_rate: 0.001
    training_noise: true
evaluate:
  gates:
    - metric: points_per_scan.mean
      min: 20000
      max: 69440
    - metric: noise_fraction         # 15 % of the returns added as noise: 0.15 / 1.15 of the scan
      min: 0.125
      max: 0.137
    - metric: drop_rate
      min: 0.001
      max: 0.3
    - metric: rerun_identical        # byte-identical on 1 and 2 threads
      min: 1
