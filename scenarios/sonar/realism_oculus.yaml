# The realism report: simulated Oculus M1200d frames beside the real Oculus ping of the shared
# data (a 2 m window, 703 range bins), compared by intensity histogram, speckle fit and mean
# intensity against range, and the shipped scorer run on the real ping unchanged.
name: sonar-realism-oculus
description: >
  Ten seconds of a simulated Oculus M1200d hovering half a metre above the pool floor, 1.5 m from
  an X, with the range window of the real ping (2 m in 703 bins), against the real Oculus ping.
runner: sonar
seed: 24
sonar:
  experiment: realism
  sensor: oculus_m1200d
  max_range_m: 2.0
  range_bins: 703
  duration_s: 10
  ping_rate_hz: 10
  realism:
    real: ../../../shared/data/real/oculus_m1200d/one_ping_8bit.raw
  scorer:
    weights: ../../models/weights/sonar_atrous.pt
  underwater:
    kind: pool
  path:
    kind: hover
    depth_m: 2.5
    hover:
      point_m: [0, -1.5]
      heading_deg: 90
