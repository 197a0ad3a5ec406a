# The 1000 validation pairs of seed_validation.yaml with normals (and GICP covariances) from 40
# neighbours instead of 10. On raw and voxelised Velodyne scans ten neighbours of a ground point
# lie along its ring, so the ground normals that fix roll are poorly defined; 40 span the next
# ring. Only the methods that use normals or covariances are run.
#   statebench run scenarios/lidar/seed_validation_normals.yaml
# About 20 minutes on 2 cores.
include: seed_validation.yaml
name: seed-validation-normals
description: >
  The 1000 validation pairs, registered raw, after 25 cm voxel means and after the DAE (pixel
  centres, pixel centroids, voxel means) by plane-ICP and GICP with 40-neighbour normals.
odometry:
  registration:
    normal_neighbours: 40
  methods: [plane-icp, voxel+plane-icp, dae+plane-icp, dae-centroid+plane-icp,
            dae-voxel+plane-icp, gicp, dae-voxel+gicp]
  voxel:
    leaf_m: 0.25
