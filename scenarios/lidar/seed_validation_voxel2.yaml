# seed_validation_bf16.yaml with the DAE's voxel inversion on 0.5 m voxels (2 x 2 pixels, 0.5 m
# high: odometry.dae.voxel_cells 2) in place of one pixel and 25 cm, and raw plane-ICP beside
# raw IRLS-ICP, on the same 1000 pairs.
#   statebench run scenarios/lidar/seed_validation_voxel2.yaml
# About 8 minutes on 2 cores.
include: seed_validation_bf16.yaml
name: seed-validation-voxel2
description: >
  The 1000 validation pairs, plane-ICP and IRLS-ICP on the raw clouds against the fast DAE
  (bfloat16) with 0.5 m voxel means of the kept pixels' points.
odometry:
  methods: [plane-icp, irls-icp, dae-voxel+plane-icp, dae-voxel+irls-icp]
  dae:
    voxel_cells: 2
