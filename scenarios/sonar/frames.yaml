# Experiment 2 of the seed (dissertation section 5.3.4, Figure 5.8): reconstruction error against
# the number of annotated frames, for every 3..6 of 7 proposed frames.
name: sonar-frames
description: >
  An orbit of the X in the pool at 10 deg/s with a bob in depth; the shipped atrous scorer
  proposes 7 frames, the simulated operator annotates them, and ASFM reconstructs the X from
  every combination of 3, 4, 5 and 6 of them.
runner: sonar
seed: 22
sonar:
  experiment: frames
  duration_s: 60
  ping_rate_hz: 10
  proposer:
    t_motion_s: 3
  scorer:
    weights: ../../models/weights/sonar_atrous.pt
  frames:
    proposed: 7
  underwater:
    kind: pool
  path:
    kind: orbit
    depth_m: 1.6
    depth_amplitude_m: 0.5
    depth_period_s: 20
    orbit:
      centre_m: [0, 0]
      radius_m: 4.5
      angular_speed_deg_s: 10
