# The validation experiment of seed_validation.yaml (the same 1000 pairs: same sessions, seed and
# protocol) for three ways of turning the DAE's mask back into a cloud:
#   dae           the seed's inversion: one point a kept pixel, at its centre and mean height;
#   dae-centroid  one point a kept pixel, at the mean x, y, z of its raw points;
#   dae-voxel     the mean of each 25 cm voxel of the kept pixels' raw points (walls keep height).
# voxel+ rows are the same 25 cm voxel means without the DAE, to tell the mask's share from the
# shrinking's. The SOR and PCL rows, which do not change, are in seed_validation.yaml.
#   statebench run scenarios/lidar/seed_validation_inversions.yaml
# About 25 minutes on 2 cores.
name: seed-validation-inversions
description: >
  The 1000 validation pairs of seed_validation.yaml, registered raw, after 25 cm voxel means, and
  after the DAE with the seed's pixel-centre inversion, the pixel-centroid and the voxel inversion.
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
  methods: [point-icp, plane-icp, irls-icp, voxel+point-icp, voxel+plane-icp, voxel+irls-icp,
            dae+point-icp, dae+plane-icp, dae+irls-icp, dae-centroid+plane-icp,
            dae-centroid+irls-icp, dae-voxel+point-icp, dae-voxel+plane-icp, dae-voxel+irls-icp]
  voxel:
    leaf_m: 0.25
  dae:
    weights: ../../models/weights/dae_campus4.pt
evaluate:
  gates:
    - {metric: methods.plane-icp.pairs, min: 1}
