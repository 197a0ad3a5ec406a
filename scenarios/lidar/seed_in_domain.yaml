# In-domain generalisation: 500 pairs from the held-out last 20 % of a fifth campus session (same
# campus, another day, seed and traffic) that the DAE never saw.
#   statebench run scenarios/lidar/seed_in_domain.yaml
include: seed_validation.yaml
name: seed-in-domain
description: 500 random pairs from a fifth campus session the DAE never saw, raw clouds.
seed: 5
odometry:
  source:
    sessions:
      - {scenario: campus_session_5.yaml}
  pairs:
    count: 500
