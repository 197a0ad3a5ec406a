# Sequential odometry on the fifth campus session (300 HDL-32E sweeps, which no DAE saw in
# training), every sweep registered onto the one before with a constant-velocity guess. In
# sequence each scan is pre-processed once, so a pair's time counts one DAE pass, not two as in
# the random pairs of seed_validation_fast.yaml. The fast DAE, raw clouds as the seed's.
#   statebench run scenarios/lidar/sequential_campus_fast.yaml
# About 4 minutes on 2 cores.
include: campus_session_5.yaml
name: sequential-campus-fast
description: >
  Sequential odometry over the 300 sweeps of campus session 5, raw and after the fast DAE's
  voxel inversion, by plane-ICP and IRLS-ICP.
runner: odometry
odometry:
  source:
    kind: sim
  protocol: sequential
  registration:
    source_voxel_m: 0
  methods: [plane-icp, irls-icp, dae+irls-icp, dae-voxel+plane-icp, dae-voxel+irls-icp]
  dae:
    weights: ../../models/weights/dae_campus4_fast.pt
evaluate:
  gates:
    - {metric: methods.dae-voxel+irls-icp.translation_m.mean, max: 0.02}
