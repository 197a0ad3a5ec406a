// Fuzz target: ARIS recordings (core/io/aris.hpp read_aris).
#include "core/io/aris.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "recording.aris");
  const std::string named = path.filename().string();
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_aris(path); });
  return 0;
}
