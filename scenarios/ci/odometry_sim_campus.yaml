# Simulated HDL-32E scans on the campus registered in random pairs (the seed protocol) with
# plane-ICP, IRLS-ICP and the small shipped DAE in front of plane-ICP, with the seed's inversion
# (dae) and with ours (dae-voxel).
name: odometry-sim-campus
description: >
  Twelve simulated HDL-32E sweeps (motion-compensated, like KITTI's) from a platform on the campus
  path with 15 % training noise; ten random pairs from the held-out end registered by each method.
runner: odometry
seed: 21
world:
  kind: campus
  seed: 5
  size_m: 120
  campus:
    tree_count: 30
platform:
  kind: waypoints
  waypoints:
    - {x_m: 36, y_m: -20, speed_mps: 3}
    - {x_m: 36, y_m: 20, speed_mps: 3}
lidar:
  sensor: hdl32e
  mount_xyz_m: [0, 0, 1.5]
  sweeps: 12
  start_s: 1.0
  options:
    rolling_shutter: false
    training_noise: true
odometry:
  source:
    kind: sim
  protocol: pairs
  pairs:
    count: 10
    held_out_fraction: 0.5
    max_gap_frames: 2
  methods: [plane-icp, irls-icp, dae+plane-icp, dae-voxel+plane-icp]
  dae:
    weights: ../../models/weights/dae_small.pt
evaluate:
  gates:
    - {metric: methods.plane-icp.translation_m.mean, max: 0.05}
    - {metric: methods.irls-icp.translation_m.mean, max: 0.05}
    - {metric: methods.irls-icp.rotation_deg.mean, max: 0.2}
    - {metric: methods.dae+plane-icp.translation_m.mean, max: 0.1}
    - {metric: methods.dae-voxel+plane-icp.translation_m.mean, max: 0.035}
    - {metric: methods.dae-voxel+plane-icp.rotation_deg.mean, max: 0.1}
