name: all
description: every key
seed: 12
enabled: false
runner: sonar
max_range_m: 10.5
rate_hz: 20
data: some/file.bin
pressures_psi: [0, 3, 12]
metrics: [ate, drift]
origin_m: [1, 2, 3]
sensor: {beams: 128, fov_deg: 130}
extra:
  on: true
gates:
  - {metric: ate, min: 0, max: 1}
