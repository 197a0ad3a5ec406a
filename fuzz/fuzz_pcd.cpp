// Fuzz target: PCD point clouds (core/io/pcd.hpp read_pcd). A cloud that reads is written again
// as DATA binary_compressed and must read back with as many points, so that the LZF writer and
// reader meet every cloud the fuzzer finds (the seed corpus holds a binary_compressed file).
#include "core/io/pcd.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "cloud.pcd");
  const std::string named = path.filename().string();
  sb::PointCloud cloud;
  if (!sb::fuzz::expect_input_error(named, [&] { cloud = sb::io::read_pcd(path); })) return 0;
  const auto again = sb::fuzz::scratch_dir() / "again.pcd";
  std::error_code ec;
  std::filesystem::remove(again, ec);
  sb::io::write_pcd(again, cloud, sb::io::PcdEncoding::binary_compressed);
  const sb::PointCloud back = sb::io::read_pcd(again);
  if (back.size() != cloud.size()) sb::fuzz::fail("binary_compressed round trip", named);
  return 0;
}
