# sequential_campus_voxel2.yaml with the width-8 fast DAE (models/weights/dae_campus4_fast8.pt):
# full sequential odometry, one DAE pass a pair, bfloat16, 0.5 m voxels.
#   statebench run scenarios/lidar/sequential_campus_fast8.yaml
# About 3 minutes on 2 cores.
include: sequential_campus_voxel2.yaml
name: sequential-campus-fast8
description: >
  Sequential odometry over the 300 sweeps of campus session 5, raw plane-ICP and IRLS-ICP against
  the width-8 fast DAE (bfloat16) with 0.5 m voxel means of the kept pixels' points.
odometry:
  dae:
    weights: ../../models/weights/dae_campus4_fast8.pt
