# Experiment 3 of the seed (dissertation section 4.3.4): calibrate once with the sweep, classify
# the configuration, then drive each configuration to 25 random reachable arm states with
# curvature control, the quasistatic model alone, and the quasistatic model plus the load network,
# and, beyond the seed, plus the posed load network (which also reads the other segments' goal
# curvatures). The classifier and the load networks are the ones Experiments 1 and 2 train
# (scenarios/softarm/classification.yaml and load_model.yaml), shipped in models/weights/.
name: softarm-end-effector
description: >
  Whole-arm control: end-effector error against the constant-curvature target for the three
  configurations and four controllers, with the shipped classifier and load networks.
runner: softarm
seed: 43
softarm:
  experiment: end-effector
  # Whole-arm curvature control needs about 12 s to settle (4 s left overshoots of 0.4 1/m).
  control: {duration_s: 12}
  configurations: [80-65-50, 80-65-35, 80-50-35]
  classification:
    weights: ../../models/weights/arm_classifier_lstm.pt
    validation_sweeps: 150
  load_model:
    training_sweeps: 12
    weights_dir: ../../models/weights
  end_effector:
    goals: 25
    methods: [curvature-control, quasistatic, quasistatic+load, quasistatic+posed-load]
evaluate:
  gates:
    - {metric: end_effector.max_commanded_psi, max: 12.0}
    - {metric: end_effector.calibration_correct, min: 3}
    # The issue's targets: quasistatic plus load within 1 cm of curvature control in every
    # configuration, from the constant-curvature target and from the goal state's tip (the posed
    # network; the seed's misses, docs/softarm.md), and the quasistatic model alone at least twice
    # as far off from the goal's tip. Against the constant-curvature target that ratio is 1.92 in
    # 80-65-50 on this seed (the lengthening floor, docs/softarm.md): in the report, not gated.
    - {metric: end_effector.80-65-50.quasistatic+posed-load.minus_curvature_control_cm, max: 1.0}
    - {metric: end_effector.80-65-35.quasistatic+posed-load.minus_curvature_control_cm, max: 1.0}
    - {metric: end_effector.80-50-35.quasistatic+posed-load.minus_curvature_control_cm, max: 1.0}
    - metric: end_effector.80-65-50.quasistatic+posed-load.goal_tip_error_cm.minus_curvature_control_cm
      max: 1.0
    - metric: end_effector.80-65-35.quasistatic+posed-load.goal_tip_error_cm.minus_curvature_control_cm
      max: 1.0
    - metric: end_effector.80-50-35.quasistatic+posed-load.goal_tip_error_cm.minus_curvature_control_cm
      max: 1.0
    - {metric: end_effector.80-65-50.quasistatic.goal_tip_error_cm.over_curvature_control, min: 2.0}
    - {metric: end_effector.80-65-35.quasistatic.goal_tip_error_cm.over_curvature_control, min: 2.0}
    - {metric: end_effector.80-50-35.quasistatic.goal_tip_error_cm.over_curvature_control, min: 2.0}
