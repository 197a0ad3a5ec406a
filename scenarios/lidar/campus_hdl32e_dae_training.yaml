# Training data for the denoising autoencoder: an HDL-32E on a Segway-like platform circling the
# campus path (the NCLT setting), with the seed work's 15 % uniform noise points.
#   statebench generate scenarios/lidar/campus_hdl32e_dae_training.yaml --out data/campus-dae
name: campus-hdl32e-dae-training
description: >
  300 HDL-32E sweeps (30 s) from a two-wheeled platform on the campus loop, with range noise,
  drop, spurious returns and 15 % training noise labelled as noise.
runner: lidar
seed: 1
world:
  kind: campus
  seed: 1
platform:
  kind: segway
  loop: true
  waypoints:
    - {x_m: 60, y_m: -44, speed_mps: 1.8}
    - {x_m: 60, y_m: 44, speed_mps: 1.8}
    - {x_m: 44, y_m: 60, speed_mps: 1.8}
    - {x_m: -44, y_m: 60, speed_mps: 1.8}
    - {x_m: -60, y_m: 44, speed_mps: 1.8}
    - {x_m: -60, y_m: -44, speed_mps: 1.8}
    - {x_m: -44, y_m: -60, speed_mps: 1.8}
    - {x_m: 44, y_m: -60, speed_mps: 1.8}
lidar:
  sensor: hdl32e
  mount_xyz_m: [0, 0, 1.1]
  sweeps: 300
  start_s: 2.0
  options:
    spurious_return_rate: 0.001
    training_noise: true
evaluate:
  gates:
    - metric: rerun_identical
      min: 1
