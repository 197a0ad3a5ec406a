// Fuzz target: PCD point clouds (core/io/pcd.hpp read_pcd).
#include "core/io/pcd.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "cloud.pcd");
  const std::string named = path.filename().string();
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_pcd(path); });
  return 0;
}
