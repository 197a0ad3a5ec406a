# The seed work's validation experiment: random pairs from the held-out last 20 % of the simulated
# HDL-32E campus session, every method of the seed's table (PCL = statistical outlier removal,
# mean k 500, std multiplier 0.25), plus GICP and the PCL reference methods.
#   statebench run scenarios/lidar/seed_validation.yaml
# Long: the PCL outlier removal alone takes seconds a scan. Lower odometry.pairs.count for a
# quick look.
include: campus_hdl32e_dae_training.yaml
name: seed-validation
description: >
  1000 random scan pairs (at most 2 frames apart) from the held-out last 20 % of the campus
  HDL-32E session the shipped DAE was trained on, registered by every method.
runner: odometry
lidar:
  options:
    rolling_shutter: false   # registered as motion-compensated scans, like KITTI's
odometry:
  source:
    kind: sim
  protocol: pairs
  pairs:
    count: 1000
    held_out_fraction: 0.2
    max_gap_frames: 2
  methods: [point-icp, plane-icp, sor+point-icp, sor+plane-icp, dae+point-icp, dae+plane-icp,
            irls-icp, sor+irls-icp, dae+irls-icp, gicp, pcl-icp, pcl-gicp]
  dae:
    weights: ../../models/weights/dae_small.pt
evaluate:
  gates:
    - {metric: methods.plane-icp.pairs, min: 1}
