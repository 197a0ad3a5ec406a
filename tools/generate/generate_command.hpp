// `statebench generate SCENARIO --out DIR`: a simulated LIDAR dataset on disk.
//
// The scenario is a lidar scenario (runner: lidar). DIR must not exist; the dataset is written to
// DIR.partial and renamed to DIR when complete, so a failure leaves no half-written dataset. The
// layout is the KITTI odometry one (see dataset_writer.hpp), plus manifest.json (scenario hash,
// seed, library versions, every file with its SHA-256).
#pragma once

#include <filesystem>
#include <string>

namespace sb::tools {

struct GenerateOptions {
  std::filesystem::path scenario;
  std::filesystem::path out;
  std::string labels = "label";  // label | npy | none
  bool timestamps = true;
  bool ply = false;
  bool nclt = false;
  bool figures = false;  // figures/NNNNNN_top_down.png and _range.png for every sweep
};

int generate_dataset(const GenerateOptions& options);

}  // namespace sb::tools
