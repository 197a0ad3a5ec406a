# A VLP-16 carried down the corridor of the indoor world.
name: indoor-vlp16
description: 30 VLP-16 sweeps walking down a corridor with rooms on both sides.
runner: lidar
seed: 3
world:
  kind: indoor
platform:
  kind: waypoints
  attitude: level
  waypoints:
    - {x_m: -6, y_m: 0, z_m: 0, speed_mps: 1.2}
    - {x_m: 6, y_m: 0, z_m: 0, speed_mps: 1.2}
lidar:
  sensor: vlp16
  mount_xyz_m: [0, 0, 1.4]
  sweeps: 30
  start_s: 1.0
evaluate:
  gates:
    - metric: points_per_scan.mean
      min: 5000
