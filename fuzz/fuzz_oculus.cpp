// Fuzz target: Oculus ping logs (core/io/oculus.hpp read_oculus_file).
#include "core/io/oculus.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "pings.oculus");
  const std::string named = path.filename().string();
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_oculus_file(path); });
  return 0;
}
