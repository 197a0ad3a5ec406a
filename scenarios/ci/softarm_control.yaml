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
    # The shipped load networks: 6.2 and 6.2 cm in 80-65-50 and 80-65-35 on these goals. In
    # 80-50-35 the seed's network misses (7.8 cm; docs/softarm.md, Experiment 3).
    - {metric: end_effector.80-65-50.quasistatic+load.mean, max: 8.0}
    - {metric: end_effector.80-65-35.quasistatic+load.mean, max: 8.0}
    # The posed load networks (trained on steady sweep samples): 4.98 and 4.35 cm, against
    # curvature control's 5.10 and 4.22, and 0.028 1/m from the goal curvatures (the seed's
    # network: 6.2 and 7.8 cm, 0.18 1/m in 80-50-35, fails these gates).
    - {metric: end_effector.80-65-50.quasistatic+posed-load.mean, max: 5.5}
    - {metric: end_effector.80-50-35.quasistatic+posed-load.mean, max: 5.5}
    - {metric: end_effector.80-50-35.quasistatic+posed-load.curvature_error_per_m.mean, max: 0.06}
    # From the tip of the held goal state itself (no lengthening floor): the posed network 0.84
    # and 0.37 cm (at most 1.07 in 80-65-50), curvature control 0.30 and 0.48; the seed's network
    # 1.55 and 3.38, the quasistatic model alone 17.1 and 8.97. Trained on every sweep sample, the posed network was 1.31 and 0.78 (before
    # the motion capture's clock was fixed; it fails).
    - {metric: end_effector.80-65-50.quasistatic+posed-load.goal_tip_error_cm.mean, max: 1.0}
    - {metric: end_effector.80-50-35.quasistatic+posed-load.goal_tip_error_cm.mean, max: 0.7}
    # The issue's targets from the goal's tip, in 80-65-50: the posed network +0.54 cm against
    # curvature control (within 1 cm), the quasistatic model alone 57 times as far off (twice).
    - metric: end_effector.80-65-50.quasistatic+posed-load.goal_tip_error_cm.minus_curvature_control_cm
      max: 1.0
    - {metric: end_effector.80-65-50.quasistatic.goal_tip_error_cm.over_curvature_control, min: 2.0}
    # The cascaded curvature loop through the settling pressure loop: 0.014 1/m (4.9 cm) on these
    # goals (through the loop that decides on each reading alone: 0.062, which fails).
    - {metric: end_effector.80-65-35.curvature-control.curvature_error_per_m.mean, max: 0.05}
    # The load matters: the quasistatic model alone leaves 0.52 1/m (14.3 cm).
    - {metric: end_effector.80-65-50.quasistatic.curvature_error_per_m.mean, min: 0.3}
    - {metric: end_effector.80-65-50.quasistatic.mean, min: 10.0}
