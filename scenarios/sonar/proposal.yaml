# Experiment 3 of the seed (dissertation section 5.3.5, Table 5.3): a 400-frame stream of a cinder
# block on a sloping bay floor; frames proposed and reconstruction SSE of every frame, every
# informative frame, naive subsampling, the association baseline and the atrous proposer.
name: sonar-proposal
description: >
  Twenty seconds at 20 pings a second of a Gemini 720i-class sonar passing a cinder block on a
  muddy slope (it is in view for about eleven), with the shipped scorer, which never saw the
  block: which frames each method hands the operator and how well ASFM reconstructs the block.
runner: sonar
seed: 23
sonar:
  experiment: proposal
  duration_s: 20
  ping_rate_hz: 20
  max_range_m: 10
  scorer:
    weights: ../../models/weights/sonar_atrous.pt
  proposer:
    # The shipped scorer gives few frames 0.99 or more; 0.9 keeps its precision on the pool's
    # validation passes and leaves candidates for five annotations (docs/sonar.md).
    t_info: 0.9
  asfm:
    # The block's bottom corners share range and bearing with its top ones: the operator clicks
    # them all, ASFM reconstructs the top four.
    features: top_
  proposal:
    association_runs: 5
  underwater:
    kind: bay
  path:
    kind: pass
    depth_m: 6.6
    depth_amplitude_m: 0.3
    depth_period_s: 20
    pass:
      start_m: [-1.5, -7]
      end_m: [-1.5, -1]
      speed_mps: 0.3
      facing: along
