# A realistic dead-reckoning run on KITTI sequence 07: scale error, heading drift and noise.
include: ../common/kitti07_ground_truth.yaml
name: kitti07-noisy-odometry
description: >
  Simulated wheel odometry on KITTI sequence 07: it reads distances 2 % long, its heading drifts
  0.02 degrees per metre, and every 10 Hz increment has 2 cm and 0.05 degrees of white noise.
runner: trajectory
seed: 2026
trajectory:
  estimate:
    source: odometry
    odometry:
      scale_error_pct: 2.0
      yaw_drift_deg_per_m: 0.02
      noise_translation_m: 0.02
      noise_rotation_deg: 0.05
evaluate:
  rpe_step_frames: 10
  gates:
    - metric: kitti.translation_pct
      max: 10.0
