# The sonar gate of CI: a short orbit of the X target in the pool, scored by the shipped atrous
# scorer, frames proposed to the simulated operator and the X reconstructed by ASFM.
name: sonar-pool-ci
description: >
  Twenty-five seconds of a Gemini 720i-class sonar orbiting an X of PVC pipes on a pool floor:
  every frame scored, informative frames proposed while the operator is free, the clicks of the
  proposed frames reconstructed by acoustic structure from motion and compared with the X.
runner: sonar
seed: 11
sonar:
  experiment: pipeline
  duration_s: 25
  ping_rate_hz: 10
  proposer:
    t_motion_s: 3
  scorer:
    weights: ../../models/weights/sonar_atrous.pt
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
      start_angle_deg: -90
evaluate:
  gates:
    - {metric: pipeline.ok, min: 1}
    - {metric: pipeline.proposed, min: 3}
    - {metric: pipeline.rms_aligned_m, max: 0.05}
    - {metric: pipeline.sse_cm2, max: 100}
    - {metric: pipeline.real_time, min: 1}
    - {metric: asfm_informative.rms_m, max: 0.02}
    - {metric: stream.average_precision, min: 0.6}
