# Recorded arm logs replayed on the simulated lab: every actuator's board-side pressure follows
# its log's readings, and the curvature the simulated motion capture then measures is compared
# with the log's, sample by sample (docs/softarm.md, "Replaying recorded logs");
# --set softarm.replay.drive=commands has the lab's pressure loop drive the pump and valves to the
# log's commands instead, so the board is compared as well. With a rig's logs,
# --set softarm.replay.logs=DIR (DIR/<configuration>/*.csv, docs/arm-log.md), it measures how far
# the simulated arm is from that rig; a gate such as
#   {metric: replay.curvature_rms_per_m, max: 0.1}
# then holds the simulator to it in CI. Markers in the tracker's own frame are registered from
# each log's base plate with --set softarm.replay.marker_frame=base-plate (and
# softarm.replay.marker_up_axis=y for a y-up tracker). The default logs are the committed
# fixture, which an earlier model of the simulated arm recorded (tests/data/softarm/README.md):
# they stand for a rig whose arm differs from today's model.
name: softarm-replay
description: >
  Arm logs replayed on the simulated arms by their pressure readings: replayed minus recorded
  curvature per configuration and segment.
runner: softarm
seed: 47
softarm:
  experiment: replay
  configurations: [80-65-50]
  replay:
    logs: ../../tests/data/softarm/calibration
