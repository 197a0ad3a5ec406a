# Campus session 2 of the seed protocol: the HDL-32E campus loop of
# campus_hdl32e_dae_training.yaml on the same campus (world seed 1), midday: its own seed
# (range noise, drops, training noise), its own start on the loop and the traffic of that time
# of day (16 parked cars, 14 pedestrians). LIDAR returns do not depend on daylight, so a
# time of day is its traffic. Scans are motion-compensated (rolling_shutter: false), like KITTI's.
# One of the four sessions the campus DAE trains on (its first 80 %) and the validation
# pairs come from (its last 20 %).
#   statebench generate scenarios/lidar/campus_session_2.yaml --out data/campus-session-2
include: campus_hdl32e_dae_training.yaml
name: campus-session-2
description: >
  Campus session 2 (midday): 300 HDL-32E sweeps (30 s) of the campus loop from 60 s,
  16 parked cars and 14 pedestrians, 15 % training noise labelled as noise.
seed: 2
world:
  campus:
    parked_car_count: 16
    pedestrian_count: 14
lidar:
  sweeps: 300
  start_s: 60.0
  options:
    rolling_shutter: false
