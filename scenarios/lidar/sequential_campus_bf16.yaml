# sequential_campus_fast.yaml with the fast DAE run in bfloat16 (odometry.dae.precision).
#   statebench run scenarios/lidar/sequential_campus_bf16.yaml
# About 3 minutes on 2 cores.
include: sequential_campus_fast.yaml
name: sequential-campus-bf16
description: >
  Sequential odometry over the 300 sweeps of campus session 5, raw and after the fast DAE's
  voxel inversion in bfloat16, by plane-ICP and IRLS-ICP.
odometry:
  methods: [plane-icp, irls-icp, dae-voxel+plane-icp, dae-voxel+irls-icp]
  dae:
    precision: bfloat16
