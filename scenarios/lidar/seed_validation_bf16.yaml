# The speed question of the validation set (DAE + IRLS-ICP against IRLS-ICP) with the fast DAE run
# in bfloat16 (odometry.dae.precision), on the same 1000 pairs as seed_validation.yaml. Raw
# IRLS-ICP runs in the same process, so the times compare. Set precision to float32 for the same
# run in float32.
#   statebench run scenarios/lidar/seed_validation_bf16.yaml
# About 6 minutes on 2 cores.
include: seed_validation_fast.yaml
name: seed-validation-bf16
description: >
  The 1000 validation pairs, IRLS-ICP on the raw clouds against the fast DAE's voxel inversion
  (bfloat16 inference) followed by IRLS-ICP and plane-ICP.
odometry:
  methods: [irls-icp, dae-voxel+irls-icp, dae-voxel+plane-icp]
  dae:
    precision: bfloat16
evaluate:
  gates:
    - {metric: methods.dae-voxel+irls-icp.translation_m.mean, max: 0.02}
