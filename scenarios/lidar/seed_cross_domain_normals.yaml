# The pairs of seed_cross_domain.yaml registered by plane-ICP with normals from 40 neighbours
# instead of 10 (see seed_validation_normals.yaml): raw, and after the DAE with the seed's
# inversion and with ours.
#   statebench run scenarios/lidar/seed_cross_domain_normals.yaml
include: seed_cross_domain.yaml
name: seed-cross-domain-normals
description: The pairs of seed_cross_domain.yaml by plane-ICP with 40-neighbour normals.
odometry:
  registration:
    normal_neighbours: 40
  methods: [plane-icp, dae+plane-icp, dae-voxel+plane-icp]
