// Fuzz target: PLY point clouds (core/io/ply.hpp read_ply).
#include "core/io/ply.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "cloud.ply");
  const std::string named = path.filename().string();
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_ply(path); });
  return 0;
}
