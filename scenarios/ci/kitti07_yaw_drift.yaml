# Odometry whose heading drifts 1 degree every 100 m: the rotational drift must read 1 deg/100 m.
include: ../common/kitti07_ground_truth.yaml
name: kitti07-yaw-drift
description: >
  Dead reckoning of simulated odometry on KITTI sequence 07 whose heading gains 0.01 degrees per
  metre travelled. The KITTI rotational error must report it.
runner: trajectory
seed: 7
trajectory:
  estimate:
    source: odometry
    odometry:
      yaw_drift_deg_per_m: 0.01
evaluate:
  gates:
    - metric: kitti.rotation_deg_per_100m
      min: 0.99
      max: 1.01
