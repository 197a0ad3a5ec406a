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
    # Twelve sets take longer to separate than one: with classification.yaml's patience of 20 the
    # LSTM stopped at epoch 54 (best 34), taking a quarter of the sweeps for a neighbouring
    # configuration (77.5 % mean recall); with 60 it runs to epoch 131 (best 71).
    patience: 60
# Experiment 1's 97 % is the target for one lab's segments (classification.yaml). Here the gates
# hold the two findings docs/softarm.md states: twelve sets are learnt nearly as well as one, and
# the sets never seen stay far below them.
evaluate:
  gates:
    - {metric: classification.lstm.mean_recall, min: 0.95}
    - {metric: classification.lstm.mean_precision, min: 0.95}
    - {metric: classification.lstm.held_out.mean_recall, max: 0.7}
