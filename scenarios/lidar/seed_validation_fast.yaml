# The 1000 validation pairs of seed_validation.yaml with the fast DAE (dae_campus4_fast.pt:
# 16/32 channels on 4 x 4 blocks, DaeArchitecture::fast), trained on the same four sessions as
# dae_campus4.pt by the command in models/weights/README.md. The raw rows are run again so that
# the times compare within one run.
#   statebench run scenarios/lidar/seed_validation_fast.yaml
# About 10 minutes on 2 cores.
include: seed_validation.yaml
name: seed-validation-fast
description: >
  The 1000 validation pairs, registered raw and after the fast DAE (pixel centres and voxel
  means) by point-ICP, plane-ICP and IRLS-ICP.
odometry:
  methods: [point-icp, plane-icp, irls-icp, dae+point-icp, dae+plane-icp, dae+irls-icp,
            dae-voxel+plane-icp, dae-voxel+irls-icp]
  dae:
    weights: ../../models/weights/dae_campus4_fast.pt
