// Fuzz target: TUM trajectories (core/io/tum.hpp read_tum).
#include "core/io/tum.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "trajectory.txt");
  const std::string named = path.filename().string();
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_tum(path); });
  return 0;
}
