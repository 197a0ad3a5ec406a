# KITTI's HDL-64E S2 on a car down a residential street, set side by side with the real KITTI
# sequence 07 scans: the realism table of docs/lidar.md.
#   statebench run scenarios/lidar/residential_hdl64e_kitti.yaml
name: residential-hdl64e-kitti
description: >
  50 HDL-64E S2 sweeps from a car (Bullet raycast vehicle) on a residential street, compared with
  the five real KITTI scans beside the repository.
runner: lidar
seed: 5
world:
  kind: residential
  seed: 2
  size_m: 200
platform:
  kind: car
  waypoints:
    - {x_m: -80, y_m: -1.05, speed_mps: 8}
    - {x_m: 0, y_m: -1.05, speed_mps: 8}
    - {x_m: 80, y_m: -1.05, speed_mps: 8}
lidar:
  sensor: hdl64e_s2
  sweeps: 50
  start_s: 3.0
lidar_eval:
  compare_kitti_dir: ../../../shared/data/real/kitti_seq07
evaluate:
  gates:
    - metric: realism.points_ratio
      min: 0.75
      max: 1.25
