# The training data of the shipped frame scorer (models/weights/sonar_atrous.pt): random orbits and
# passes over the X in the pool, written by `statebench generate` as labelled image-folder logs
# (models/weights/README.md has the commands).
name: sonar-scorer-training
description: >
  Sixteen thirty-second passes over an X of PVC pipes in the pool for training and four for
  validation, each a random orbit or straight pass with a bob in depth, labelled by the
  simulator's ground truth (informative: three visible features of the X).
runner: sonar
seed: 31
sonar:
  experiment: pipeline
  duration_s: 10
  ping_rate_hz: 10
  scorer:
    passes: 16
    validation_passes: 4
    pass_duration_s: 30
  underwater:
    kind: pool
  path:
    kind: orbit
    depth_m: 1.6
    orbit:
      radius_m: 4.5
