# Experiment 1 of the seed (dissertation section 5.3.3, Table 5.2): average precision of the four
# frame scorers trained on X-pool frames, tested on objects they never saw.
name: sonar-transfer
description: >
  The atrous CNN, the two- and three-layer CNNs and DCT + SVM, each trained three times on random
  inspection passes over an X in the pool, with and without 600 seeding frames of the
  multi-object pool (X, square, triangle, T), and tested on the multi-object pool with and without
  the X.
runner: sonar
seed: 21
sonar:
  experiment: transfer
  ping_rate_hz: 10
  transfer:
    scorers: [atrous, cnn2, cnn3, dct-svm]
    x_passes: 8
    validation_passes: 2
    seeding_passes: 4
    seeding_frames: 600
    test_passes: 4
    pass_duration_s: 30
    repeats: 3
    # Half the passes circle a random point of the pool rather than a target, so the test pools
    # hold frames without a target (about half informative, not 88 %).
    off_target_fraction: 0.5
  scorer:
    epochs: 12
    patience: 4
