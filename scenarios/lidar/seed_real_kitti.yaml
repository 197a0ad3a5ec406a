# The real KITTI sequence 07 scans beside the repository, every method of the seed's table.
include: ../ci/odometry_kitti07.yaml
name: seed-real-kitti
description: The five real KITTI sequence 07 scans registered in sequence by every method.
odometry:
  methods: [point-icp, plane-icp, sor+point-icp, sor+plane-icp, dae+point-icp, dae+plane-icp,
            dae-voxel+point-icp, dae-voxel+plane-icp, irls-icp, sor+irls-icp, dae+irls-icp,
            dae-voxel+irls-icp, gicp, pcl-icp, pcl-gicp]
  dae:
    weights: ../../models/weights/dae_campus4.pt
