// `statebench convert IN OUT`: point clouds between the formats of core/io (sonar logs:
// tools/cli/convert_sonar.hpp).
//
// Formats by extension: .bin KITTI velodyne scan, .ply, .pcd (binary; --ascii for text,
// --compressed for DATA binary_compressed), .csv and
// .txt text clouds (write: CSV with a header), .npy (write: float32 N x 7 of x, y, z, intensity,
// time, ring, label; read: float32 or float64 N x 3 or more, x y z [intensity]). --from and --to
// override the extension, and add nclt (velodyne_sync .bin) and nclt-hits (velodyne_hits.bin,
// all packets in one cloud, time = packet utime offset from the first packet).
#pragma once

#include <string>
#include <vector>

namespace sb::tools {

struct ConvertOptions {
  std::string in, out;
  std::string from, to;     // empty: from the extension
  bool ascii = false;       // PCD text output
  bool compressed = false;  // PCD binary_compressed output
  bool force = false;       // replace an existing OUT
  // Sonar logs only: > 0 stamps frame k at k x this (Oculus pings of message version 0 and 1
  // carry no time); 0 keeps the log's stamps.
  double frame_period_s = 0.0;
};

// Prints the point count and bounds to stdout. Throws InputError (bad input) and UsageError.
int convert_cloud(const ConvertOptions& options);

// The format names accepted by --from and --to.
const std::vector<std::string>& cloud_formats();

}  // namespace sb::tools
