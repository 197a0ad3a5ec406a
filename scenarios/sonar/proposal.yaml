# Experiment 3 of the seed (dissertation section 5.3.5, Table 5.3): a 400-frame stream of a cinder
# block on a sloping bay floor; frames proposed and reconstruction SSE of every frame, every
# informative frame, naive subsampling, the association baseline and the atrous proposer.
name: sonar-proposal
description: >
  Twenty seconds at 20 pings a second of a Gemini 720i-class sonar circling a cinder block on a
  muddy slope, with a scorer trained on the X in the pool only (the block is an object it never
  saw): which frames each method hands the operator and how well ASFM reconstructs the block.
runner: sonar
seed: 23
sonar:
  experiment: proposal
  duration_s: 20
  ping_rate_hz: 20
  max_range_m: 10
  scorer:
    passes: 8
    validation_passes: 2
  proposal:
    association_runs: 5
  underwater:
    kind: bay
  path:
    kind: orbit
    depth_m: 5.5
    depth_amplitude_m: 0.5
    depth_period_s: 20
    orbit:
      centre_m: [0, 0]
      radius_m: 4
      angular_speed_deg_s: 9
      start_angle_deg: -90
