# Cross-domain generalisation: KITTI-like HDL-64E residential scans, the same campus-trained DAE
# with no retraining, 500 pairs, raw clouds as in the validation experiment.
#   statebench run scenarios/lidar/seed_cross_domain.yaml
name: seed-cross-domain
description: 500 random pairs of simulated HDL-64E residential scans, the campus DAE unchanged.
runner: odometry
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
  sweeps: 100
  start_s: 3.0
  options:
    rolling_shutter: false
odometry:
  source:
    kind: sim
  protocol: pairs
  pairs:
    count: 500
    held_out_fraction: 1.0
    max_gap_frames: 2
  registration:
    source_voxel_m: 0
  methods: [point-icp, plane-icp, sor+point-icp, sor+plane-icp, dae+point-icp, dae+plane-icp,
            dae-voxel+point-icp, dae-voxel+plane-icp, irls-icp, sor+irls-icp, dae+irls-icp,
            dae-voxel+irls-icp, gicp, pcl-icp, pcl-gicp]
  dae:
    weights: ../../models/weights/dae_campus4.pt
evaluate:
  gates:
    - {metric: methods.plane-icp.pairs, min: 1}
