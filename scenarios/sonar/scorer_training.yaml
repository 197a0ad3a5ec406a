# The training data of the shipped frame scorer (models/weights/sonar_atrous.pt): random orbits and
# passes over PVC pipe targets in the pool and on the bay's muddy slope, and over moored objects,
# written by `statebench generate` as labelled image-folder logs (models/weights/README.md has the
# commands). The cinder block is not among them: Experiment 3 scores an object the scorer never
# saw.
name: sonar-scorer-training
description: >
  Sixteen thirty-second passes for training and four for validation, taken in turn over the X in
  the pool, the pool with all four pipe shapes, pipe targets on the bay's slope, a moored box and
  a moored cylinder; each a random
  orbit or straight pass with a bob in depth, labelled by the simulator's ground truth
  (informative: three visible features of one target).
runner: sonar
seed: 31
sonar:
  experiment: pipeline
  duration_s: 10
  ping_rate_hz: 10
  scorer:
    scenes: [x-pool, bay-x, multi-pool, bay-triangle, moored-box, bay-square, moored-cylinder, bay-t]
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
