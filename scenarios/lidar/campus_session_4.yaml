# Campus session 4 of the seed protocol: the HDL-32E campus loop of
# campus_hdl32e_dae_training.yaml on the same campus (world seed 1), evening: its own seed
# (range noise, drops, training noise), its own start on the loop and the traffic of that time
# of day (6 parked cars, 4 pedestrians). LIDAR returns do not depend on daylight, so a
# time of day is its traffic. Scans are motion-compensated (rolling_shutter: false), like KITTI's.
# One of the four sessions the campus DAE trains on (its first 80 %) and the validation
# pairs come from (its last 20 %).
#   statebench generate scenarios/lidar/campus_session_4.yaml --out data/campus-session-4
include: campus_hdl32e_dae_training.yaml
name: campus-session-4
description: >
  Campus session 4 (evening): 300 HDL-32E sweeps (30 s) of the campus loop from 180 s,
  6 parked cars and 4 pedestrians, 15 % training noise labelled as noise.
seed: 4
world:
  campus:
    parked_car_count: 6
    pedestrian_count: 4
lidar:
  sweeps: 300
  start_s: 180.0
  options:
    rolling_shutter: false
