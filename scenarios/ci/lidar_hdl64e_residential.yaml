# A car with KITTI's HDL-64E S2 on a residential street, compared with real KITTI scans.
name: lidar-hdl64e-residential
description: >
  Two HDL-64E S2 sweeps from a car (Bullet raycast vehicle on uneven ground) driving down a
  residential street, set side by side with the real KITTI sequence 07 scans.
runner: lidar
seed: 5
world:
  kind: residential
  seed: 2
  size_m: 160
platform:
  kind: car
  waypoints:
    - {x_m: -60, y_m: -1.05, speed_mps: 8}
    - {x_m: -20, y_m: -1.05, speed_mps: 8}
    - {x_m: 20, y_m: -1.05, speed_mps: 8}
lidar:
  sensor: hdl64e_s2
  mount_xyz_m: [0, 0, 1.73]
  sweeps: 2
  start_s: 3.0
lidar_eval:
  compare_kitti_dir: ../../../shared/data/real/kitti_seq07
evaluate:
  gates:
    - metric: realism.points_ratio    # points per scan within 25 % of the real scans
      min: 0.75
      max: 1.25
    - metric: rerun_identical
      min: 1
