// `statebench train dae --data DIR... --out FILE`: trains the denoising autoencoder on simulated
// datasets written by `statebench generate`, with a progress bar, the validation loss of every
// epoch, early stopping and a seed.
#pragma once

#include <string>
#include <vector>

namespace sb::tools {

struct TrainDaeArgs {
  std::vector<std::string> data;
  std::string out;
  std::string network;  // seed, light or fast; empty: light (the seed's with --width 32)
  int width = 0;        // channels of the first stage; 0: the network's own
  int epochs = 15;
  int patience = 3;
  double learning_rate = 3e-3;
  std::uint64_t seed = 1;
  int threads = 2;
  int max_scans = 0;
  double first_fraction = 1.0;
  std::string device = "cpu";
  bool force = false;
};

int train_dae_command(const TrainDaeArgs& args);

}  // namespace sb::tools
