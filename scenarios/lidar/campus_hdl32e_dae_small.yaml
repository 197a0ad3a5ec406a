# The training data of the shipped models/weights/dae_small.pt: the first 60 sweeps (6 s) of the
# DAE training scenario.
include: campus_hdl32e_dae_training.yaml
name: campus-hdl32e-dae-small
lidar:
  sweeps: 60
