# seed_validation_voxel2.yaml with the fast DAE at width 8 (models/weights/dae_campus4_fast8.pt:
# 8/16 channels on the 4 x 4 blocks instead of 16/32, the same data and mask quality), bfloat16,
# 0.5 m voxels: the scenario of the speed target, DAE + IRLS-ICP against IRLS-ICP, on the same
# 1000 pairs.
#   statebench run scenarios/lidar/seed_validation_fast8.yaml
# About 6 minutes on 2 cores.
include: seed_validation_voxel2.yaml
name: seed-validation-fast8
description: >
  The 1000 validation pairs, plane-ICP and IRLS-ICP on the raw clouds against the width-8 fast
  DAE (bfloat16) with 0.5 m voxel means of the kept pixels' points.
odometry:
  dae:
    weights: ../../models/weights/dae_campus4_fast8.pt
