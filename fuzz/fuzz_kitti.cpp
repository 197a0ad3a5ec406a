// Fuzz target: KITTI odometry files (core/io/kitti.hpp): every input goes to all four readers,
// read_kitti_scan, read_kitti_poses, read_kitti_times and read_kitti_calib (a text file is a
// well-formed scan when its size is a multiple of 16, so the binary reader gets text too).
#include "core/io/kitti.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "kitti.bin");
  const std::string named = path.filename().string();
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_kitti_scan(path); });
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_kitti_poses(path); });
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_kitti_times(path); });
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_kitti_calib(path).entries.size(); });
  return 0;
}
