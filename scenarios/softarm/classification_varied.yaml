# Experiment 1 on calibration sweeps that differ as a rig's do: each sweep's pump speed drawn from
# 0.5-1 of full speed and its lead from 0.2-0.5 s. Here the fully connected network falls behind
# the LSTM, as in the seed; docs/softarm.md, Experiment 1, "Sweeps that differ".
include: classification.yaml
name: softarm-classification-varied
description: >
  Configuration classification from calibration sweeps whose pump speed and lead vary from sweep
  to sweep: LSTM against the fully connected baseline on 450 validation sweeps.
softarm:
  calibration_sweep:
    pump_speed_min: 0.5
    lead_jitter_s: 0.3
evaluate:
  gates:
    - {metric: classification.lstm.mean_precision, min: 0.97}
    - {metric: classification.lstm.mean_recall, min: 0.97}
    # The seed's ranking: the fully connected network is the weaker one (86.44 % here).
    - {metric: classification.fc.mean_recall, max: 0.95}
