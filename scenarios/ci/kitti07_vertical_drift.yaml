# Odometry that climbs 1 cm for every metre driven: the KITTI metric must report 1 % drift.
include: ../common/kitti07_ground_truth.yaml
name: kitti07-vertical-drift
description: >
  Dead reckoning of simulated odometry on KITTI sequence 07 with a vertical drift of 1 % of the
  distance travelled and no other error. The KITTI devkit metric must report that drift.
runner: trajectory
seed: 7
trajectory:
  estimate:
    source: odometry
    odometry:
      vertical_drift_pct: 1.0
evaluate:
  ate_alignment: none
  gates:
    - metric: kitti.translation_pct
      min: 0.99
      max: 1.01
    - metric: kitti.rotation_deg_per_100m
      max: 1.0e-5
