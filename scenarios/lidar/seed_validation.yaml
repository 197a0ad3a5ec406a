# The seed work's validation experiment: 1000 random pairs, 250 from the held-out last 20 % of
# each of the four campus sessions the DAE was trained on (its first 80 %), every method of the
# seed's table (PCL = statistical outlier removal, mean k 500, std multiplier 0.25), plus GICP,
# the PCL reference methods and our voxel inversion of the DAE (dae-voxel). As in the seed, the
# standard methods register the raw clouds (registration.source_voxel_m: 0; the presets' default
# is a 0.5 m voxel subsample).
#   statebench run scenarios/lidar/seed_validation.yaml
# Long (about two hours on 2 cores: PCL's outlier removal takes seconds a scan, pcl-icp and
# pcl-gicp seconds a pair). Lower odometry.pairs.count, or drop methods, for a quick look.
name: seed-validation
description: >
  1000 random scan pairs (at most 2 frames apart) from the held-out last 20 % of the four campus
  HDL-32E sessions the DAE was trained on, registered by every method on the raw clouds.
runner: odometry
seed: 1
odometry:
  source:
    kind: sessions
    sessions:
      - {scenario: campus_session_1.yaml}
      - {scenario: campus_session_2.yaml}
      - {scenario: campus_session_3.yaml}
      - {scenario: campus_session_4.yaml}
  protocol: pairs
  pairs:
    count: 1000
    held_out_fraction: 0.2
    max_gap_frames: 2
  registration:
    source_voxel_m: 0
  methods: [point-icp, plane-icp, sor+point-icp, sor+plane-icp, dae+point-icp, dae+plane-icp,
            dae-voxel+point-icp, dae-voxel+plane-icp, irls-icp, sor+irls-icp, dae+irls-icp,
            dae-voxel+irls-icp, gicp, pcl-icp, pcl-gicp]
  dae:
    weights: ../../models/weights/dae_campus4.pt
evaluate:
  gates:
    - {metric: methods.plane-icp.pairs, min: 1}
