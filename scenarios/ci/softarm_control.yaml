# The soft-arm gate of CI: a calibration sweep per configuration classified by the shipped LSTM,
# and whole-arm control of every configuration to a few random goals with the shipped load
# networks, the seed's and the posed ones (models/weights/README.md says how they were trained).
name: softarm-ci
description: >
  Calibrate and classify each of the three configurations with the shipped classifier, then drive
  each to three random reachable states by curvature control, the quasistatic model alone, the
  quasistatic model plus the shipped load networks and plus the shipped posed load networks.
runner: softarm
seed: 7
softarm:
  experiment: end-effector
  # Whole-arm curvature control needs about 12 s to settle (4 s left overshoots of 0.4 1/m).
  control: {duration_s: 12}
  configurations: [80-65-50, 80-65-35, 80-50-35]
  classification:
    weights: ../../models/weights/arm_classifier_lstm.pt
    validation_sweeps: 4
  load_model:
    training_sweeps: 1
    weights_dir: ../../models/weights
  end_effector:
    goals: 3
    methods: [curvature-control, quasistatic, quasistatic+load, quasistatic+posed-load]
evaluate:
  gates:
    - {metric: end_effector.calibration_correct, min: 3}
    - {metric: classification.lstm.mean_recall, min: 0.9}
    - {metric: end_effector.max_commanded_psi, max: 12.0}
    # The shipped load networks: 5.5 cm in 80-65-50 and 5.1 cm in 80-50-35 on these goals.
    - {metric: end_effector.80-65-50.quasistatic+load.mean, max: 8.0}
    - {metric: end_effector.80-50-35.quasistatic+load.mean, max: 8.0}
    # The posed load networks where the seed's miss: 3.3 cm in 80-50-35 against curvature
    # control's 3.7 (the seed's network, 5.1 cm, fails this gate).
    - {metric: end_effector.80-50-35.quasistatic+posed-load.mean, max: 4.5}
    # The cascaded curvature loop: 4.9 cm on these goals (the direct loop's 11.0 cm fails).
    - {metric: end_effector.80-65-35.curvature-control.mean, max: 9.0}
    - {metric: end_effector.80-65-50.quasistatic.mean, min: 15.0}
