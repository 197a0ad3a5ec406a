# The ground truth evaluated against itself: every error must be zero.
include: ../common/kitti07_ground_truth.yaml
name: kitti07-identity
description: KITTI sequence 07 ground truth against an exact copy of itself.
runner: trajectory
trajectory:
  estimate:
    source: file
    format: kitti
    poses: ../../../shared/data/real/kitti_poses/07.txt
    times: ../../../shared/data/real/kitti_poses/07_times.txt
evaluate:
  gates:
    - metric: ate.rmse_m
      max: 1.0e-9
    - metric: rpe.translation_m.max
      max: 1.0e-9
    - metric: kitti.translation_pct
      max: 1.0e-9
    - metric: kitti.rotation_deg_per_100m
      max: 1.0e-5
