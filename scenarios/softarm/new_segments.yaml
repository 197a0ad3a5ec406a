# Experiment 3 in a lab with other segments: the networks belong to the segments they were
# trained on (docs/softarm.md), so a lab that builds new segments records sweeps on them and trains
# again. This scenario does all of it in one run on the segments of arm seed 2: it records the
# calibration and training sweeps, trains the LSTM classifier and the load networks (the seed's and
# the posed ones) on them, then calibrates, classifies and drives each configuration to 25 random
# reachable arm states, as end_effector.yaml does with the shipped networks of arm seed 1. The
# trained networks are written to the run folder's models/. Other labs: change arm_seed.
name: softarm-new-segments
description: >
  Whole-arm control on another set of built segments (arm seed 2), with a classifier and load
  networks trained on them in the same run.
runner: softarm
seed: 43
softarm:
  experiment: end-effector
  arm_seed: 2
  control: {duration_s: 12}
  configurations: [80-65-50, 80-65-35, 80-50-35]
  classification:
    recorded_sweeps: 60
    train_sweeps: 600
    validation_sweeps: 150
    classifiers: [lstm]
    epochs: 500
    patience: 20
  load_model:
    training_sweeps: 12
  end_effector:
    goals: 25
    methods: [curvature-control, quasistatic, quasistatic+load, quasistatic+posed-load]
evaluate:
  gates:
    - {metric: end_effector.max_commanded_psi, max: 12.0}
    - {metric: classification.lstm.mean_precision, min: 0.97}
    - {metric: classification.lstm.mean_recall, min: 0.97}
    - {metric: end_effector.calibration_correct, min: 3}
    # The issue's targets, as end_effector.yaml gates them, and here also the quasistatic model
    # alone at least twice as far off as curvature control from the constant-curvature target
    # (2.55 / 2.75 / 2.82 on these segments; on arm seed 1's, 1.92 in 80-65-50: docs/softarm.md).
    - {metric: end_effector.80-65-50.quasistatic+posed-load.minus_curvature_control_cm, max: 1.0}
    - {metric: end_effector.80-65-35.quasistatic+posed-load.minus_curvature_control_cm, max: 1.0}
    - {metric: end_effector.80-50-35.quasistatic+posed-load.minus_curvature_control_cm, max: 1.0}
    - metric: end_effector.80-65-50.quasistatic+posed-load.goal_tip_error_cm.minus_curvature_control_cm
      max: 1.0
    - metric: end_effector.80-65-35.quasistatic+posed-load.goal_tip_error_cm.minus_curvature_control_cm
      max: 1.0
    - metric: end_effector.80-50-35.quasistatic+posed-load.goal_tip_error_cm.minus_curvature_control_cm
      max: 1.0
    - {metric: end_effector.80-65-50.quasistatic.over_curvature_control, min: 2.0}
    - {metric: end_effector.80-65-35.quasistatic.over_curvature_control, min: 2.0}
    - {metric: end_effector.80-50-35.quasistatic.over_curvature_control, min: 2.0}
    - {metric: end_effector.80-65-50.quasistatic.goal_tip_error_cm.over_curvature_control, min: 2.0}
    - {metric: end_effector.80-65-35.quasistatic.goal_tip_error_cm.over_curvature_control, min: 2.0}
    - {metric: end_effector.80-50-35.quasistatic.goal_tip_error_cm.over_curvature_control, min: 2.0}
