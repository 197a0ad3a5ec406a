# Beyond the seed: does a configuration classifier carry over to segments it never saw? The LSTM
# trains on the calibration sweeps of 12 sets of built segments (arm seeds 1 to 12, each set with
# its own manufacturing variation) and classifies the sweeps of 4 further sets (arm seeds 13 to
# 16). docs/softarm.md, Experiment 1, has the result and why it stays far below the seen sets.
include: classification.yaml
name: softarm-segment-sets
description: >
  The LSTM configuration classifier trained on 12 sets of built segments, scored on their
  validation sweeps and on the calibration sweeps of 4 held-out sets.
softarm:
  classification:
    classifiers: [lstm]
    segment_sets: 12
    recorded_sweeps: 30
    train_sweeps: 150
    validation_sweeps: 20
    held_out_segment_sets: 4
    held_out_sweeps: 50
