include: base.yaml
name: fuzzed
max_range_m: 50
sensor:
  fov_deg: 90
gates:
  - metric: rpe
    max: 2.5
