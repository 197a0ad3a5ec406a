# The validation experiment with plain ICP's wide correspondence gate (5 m instead of our 1 m):
# the noise points then reach the standard methods, which is where the seed saw the DAE help most.
# 200 pairs, the methods without PCL's slow steps.
#   statebench run scenarios/lidar/seed_validation_wide_gate.yaml
include: seed_validation.yaml
name: seed-validation-wide-gate
description: >
  200 random pairs from the four campus sessions' held-out ends, raw clouds, a 5 m correspondence
  gate.
odometry:
  pairs:
    count: 200
  registration:
    max_correspondence_m: 5
  methods: [point-icp, plane-icp, dae+point-icp, dae+plane-icp, dae-points+plane-icp, irls-icp,
            dae+irls-icp, gicp]
