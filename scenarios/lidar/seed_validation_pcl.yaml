# The PCL reference methods on 100 pairs of the validation set (the same sessions and protocol as
# seed_validation.yaml), beside our plane-ICP and IRLS-ICP on the same pairs. PCL's ICP and GICP
# take seconds a pair on raw clouds, which is why they are not in the 1000-pair runs.
#   statebench run scenarios/lidar/seed_validation_pcl.yaml
# About 15 minutes on 2 cores.
include: seed_validation.yaml
name: seed-validation-pcl
description: 100 validation pairs registered raw by pcl-icp and pcl-gicp, with ours beside them.
odometry:
  pairs:
    count: 100
  methods: [plane-icp, irls-icp, dae-voxel+plane-icp, pcl-icp, pcl-gicp]
