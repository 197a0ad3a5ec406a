# sequential_campus_bf16.yaml with the DAE's voxel inversion on 0.5 m voxels
# (odometry.dae.voxel_cells 2).
#   statebench run scenarios/lidar/sequential_campus_voxel2.yaml
# About 3 minutes on 2 cores.
include: sequential_campus_bf16.yaml
name: sequential-campus-voxel2
description: >
  Sequential odometry over the 300 sweeps of campus session 5, raw and after the fast DAE
  (bfloat16) with 0.5 m voxel means, by plane-ICP and IRLS-ICP.
odometry:
  dae:
    voxel_cells: 2
