# In-domain generalisation: a campus session the DAE never saw (another world seed and route
# start), 500 pairs.
include: seed_validation.yaml
name: seed-in-domain
description: 500 random pairs from a fifth campus session the DAE never saw.
seed: 5
world:
  seed: 5
lidar:
  start_s: 40.0
  sweeps: 200
odometry:
  pairs:
    count: 500
    held_out_fraction: 1.0
