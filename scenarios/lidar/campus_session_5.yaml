# Campus session 5 of the seed protocol: the HDL-32E campus loop of
# campus_hdl32e_dae_training.yaml on the same campus (world seed 1), a fifth day, late morning:
# its own seed (range noise, drops, training noise), its own start on the loop and the traffic
# of that time of day (10 parked cars, 6 pedestrians). LIDAR returns do not depend on daylight,
# so a time of day is its traffic. Scans are motion-compensated (rolling_shutter: false), like
# KITTI's.
# The in-domain generalisation session: the DAE never sees it.
#   statebench generate scenarios/lidar/campus_session_5.yaml --out data/campus-session-5
include: campus_hdl32e_dae_training.yaml
name: campus-session-5
description: >
  Campus session 5 (a fifth day, late morning): 300 HDL-32E sweeps (30 s) of the campus loop
  from 215 s, 10 parked cars and 6 pedestrians, 15 % training noise labelled as noise.
seed: 5
world:
  campus:
    parked_car_count: 10
    pedestrian_count: 6
lidar:
  sweeps: 300
  start_s: 215.0
  options:
    rolling_shutter: false
