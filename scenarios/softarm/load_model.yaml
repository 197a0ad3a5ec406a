# Experiment 2 of the seed (dissertation section 4.3.3): each loaded segment (80, 65 and 50 mm, in
# every load state of the three configurations) driven to 25 curvatures across its range by
# curvature control (motion-capture feedback), individual curve fits, one surface fit per width,
# and the deep load network, each on top of the quasistatic model; and, beyond the seed, the posed
# load network (the other segments are vented here; it reads them where it expects them to droop).
name: softarm-load-model
description: >
  Single-segment curvature control accuracy of the load models, trained on simulated sweeps of
  the three configurations.
runner: softarm
seed: 42
softarm:
  experiment: load-model
  configurations: [80-65-50, 80-65-35, 80-50-35]
  load_model:
    training_sweeps: 12
    goals: 25
    methods: [curvature-control, individual-fit, surface-fit, quasistatic+load, quasistatic,
              quasistatic+posed-load]
evaluate:
  gates:
    - {metric: load_model.max_commanded_psi, max: 12.0}
