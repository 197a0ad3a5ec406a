# KITTI odometry sequence 07 ground truth (1101 poses of the left camera, 10 Hz), read from the
# real data beside the repository. Included by the scenarios that evaluate against it.
trajectory:
  ground_truth:
    format: kitti
    poses: ../../../shared/data/real/kitti_poses/07.txt
    times: ../../../shared/data/real/kitti_poses/07_times.txt
  estimate:
    odometry:
      up_axis: [0, -1, 0]   # KITTI camera frames: y points down
