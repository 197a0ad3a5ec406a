# Campus session 3 of the seed protocol: the HDL-32E campus loop of
# campus_hdl32e_dae_training.yaml on the same campus (world seed 1), afternoon: its own seed
# (range noise, drops, training noise), its own start on the loop and the traffic of that time
# of day (12 parked cars, 8 pedestrians). LIDAR returns do not depend on daylight, so a
# time of day is its traffic. Scans are motion-compensated (rolling_shutter: false), like KITTI's.
# One of the four sessions the campus DAE trains on (its first 80 %) and the validation
# pairs come from (its last 20 %).
#   statebench generate scenarios/lidar/campus_session_3.yaml --out data/campus-session-3
include: campus_hdl32e_dae_training.yaml
name: campus-session-3
description: >
  Campus session 3 (afternoon): 300 HDL-32E sweeps (30 s) of the campus loop from 120 s,
  12 parked cars and 8 pedestrians, 15 % training noise labelled as noise.
seed: 3
world:
  campus:
    parked_car_count: 12
    pedestrian_count: 8
lidar:
  sweeps: 300
  start_s: 120.0
  options:
    rolling_shutter: false
