#include "tools/cli/train.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include "core/error.hpp"
#include "estimators/lidar/dae.hpp"
#include "tools/cli/progress.hpp"
#include "tools/cli/train_common.hpp"

namespace sb::tools {

int train_dae_command(const TrainDaeArgs& a) {
  if (a.data.empty()) throw UsageError("train dae needs --data: folders written by generate");
  // Before any scan is read: an --out that cannot be written would fail only after the training.
  check_output_file(a.out, "--out " + a.out, a.force);
  if (std::filesystem::exists(a.out)) {
    // The files training reads (the KITTI layout of generate): weights must not replace one.
    std::vector<std::filesystem::path> inputs;
    for (const std::string& dir : a.data) {
      inputs.push_back(std::filesystem::path(dir) / "manifest.json");
      for (const char* sub : {"velodyne", "labels"}) {
        std::error_code ec;
        for (std::filesystem::directory_iterator it(std::filesystem::path(dir) / sub, ec), end;
             !ec && it != end; it.increment(ec)) {
          inputs.push_back(it->path());
        }
      }
    }
    refuse_input_as_output(a.out, "--out " + a.out, inputs, "a file of --data");
  }
  est::DaeTrainOptions o;
  o.data_dirs = a.data;
  if (a.network.empty()) {
    o.architecture = a.width == 32 ? est::DaeArchitecture::seed() : est::DaeArchitecture::light();
  } else {
    o.architecture = est::DaeArchitecture::named(a.network);  // the CLI checks the name
  }
  if (a.width > 0) o.architecture.width = a.width;
  o.epochs = a.epochs;
  o.patience = a.patience;
  o.learning_rate = a.learning_rate;
  o.seed = a.seed;
  o.threads = a.threads;
  o.max_scans = a.max_scans;
  o.first_fraction = a.first_fraction;
  o.device = learn::parse_device(a.device);  // CLI checks the name
  try {
    learn::require_device(o.device);  // before reading any data
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }

  std::unique_ptr<Progress> bar;
  int bar_epoch = 0;
  const auto progress = [&](const learn::FitProgress& p) {
    if (p.epoch != bar_epoch) {
      if (bar) bar->finish();
      bar = std::make_unique<Progress>(
          "epoch " + std::to_string(p.epoch) + "/" + std::to_string(p.epochs),
          static_cast<std::size_t>(p.batches));
      bar_epoch = p.epoch;
    }
    bar->update(static_cast<std::size_t>(p.batch));
    if (p.epoch_done) {
      bar->finish();
      std::cerr << "epoch " << p.epoch << ": train loss " << p.train_loss << ", validation loss "
                << p.validation_loss << (p.improved ? " (best)" : "") << "\n";
    }
  };
  const est::DaeTrainResult r = est::train_dae(o, a.out, progress);
  std::cout << "trained on " << r.train_scans << " scans (" << r.validation_scans
            << " held out); best epoch " << r.fit.best_epoch << ", validation loss "
            << r.fit.best_validation_loss << (r.fit.stopped_early ? ", stopped early" : "")
            << "\nmask on the validation scans: precision " << r.validation_quality.precision()
            << ", recall " << r.validation_quality.recall() << ", noise removed "
            << r.validation_quality.noise_removed() << "; inference " << r.inference_s * 1e3
            << " ms a scan\nweights: " << r.out_path << " (data manifest " << r.data_manifest_hash
            << ")\n";
  return 0;
}

}  // namespace sb::tools
