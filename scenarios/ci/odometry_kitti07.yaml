# The real KITTI sequence 07 scans (HDL-64E, frames 0-4) registered in sequence with plane-ICP and
# IRLS-ICP: every pair within 3 cm and 0.1 degrees of the ground truth.
name: odometry-kitti07
description: >
  Sequential registration of the five real KITTI sequence 07 scans beside the repository, ground
  truth from the KITTI poses and calib Tr.
runner: odometry
odometry:
  source:
    kind: kitti
    kitti:
      velodyne_dir: ../../../shared/data/real/kitti_seq07
      poses: ../../../shared/data/real/kitti_seq07/poses_seq07_subset.txt
      times: ../../../shared/data/real/kitti_seq07/times_seq07_subset.txt
      calib: ../../../shared/data/real/kitti_seq07/calib.txt
  protocol: sequential
  methods: [plane-icp, irls-icp, voxel+plane-icp]
evaluate:
  gates:
    - {metric: methods.plane-icp.translation_m.max, max: 0.03}
    - {metric: methods.plane-icp.rotation_deg.max, max: 0.1}
    - {metric: methods.irls-icp.translation_m.max, max: 0.03}
    - {metric: methods.irls-icp.rotation_deg.max, max: 0.1}
